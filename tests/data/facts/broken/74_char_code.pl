% a person's initial written as a character code, 0'k (refused: write 107 or 'k')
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
person(kim, 0'k).
