% a person's name saved in Latin-1 (Jos\xe9) instead of UTF-8: refused at that byte, with "save the file as UTF-8" (SWI-Prolog 9.0.4's reader misreads damaged UTF-8)
room(kitchen).
room(bedroom).
door(kitchen_door).
interior(hall).

connection(kitchen, kitchen_door, east, 100).
connection(kitchen_door, hall, east, 100).
connection(hall, bedroom, east, 100).

waypoint(kitchen, 0.0, 0.0, 0.0).
waypoint(kitchen_door, 1.0, 0.0, 0.0).
waypoint(hall, 2.0, 0.0, 0.0).
waypoint(bedroom, 3.0, 0.0, 0.0).
person(jose, 'José').
