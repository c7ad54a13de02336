% a cost written as a radix number, 16'64 (refused: write 100)
room(kitchen).
room(bedroom).
door(kitchen_door).
interior(hall).

connection(kitchen, kitchen_door, east, 100).
connection(kitchen_door, hall, east, 100).
connection(hall, bedroom, east, 16'64).

waypoint(kitchen, 0.0, 0.0, 0.0).
waypoint(kitchen_door, 1.0, 0.0, 0.0).
waypoint(hall, 2.0, 0.0, 0.0).
waypoint(bedroom, 3.0, 0.0, 0.0).
