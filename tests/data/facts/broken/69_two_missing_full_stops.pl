% two facts in a row without their full stop, and a comment between
room(kitchen).
room(bedroom)
door(kitchen_door) % the only door
interior(hall).

connection(kitchen, kitchen_door, east, 100).
connection(kitchen_door, hall, east, 100).
connection(hall, bedroom, east, 100).

waypoint(kitchen, 0.0, 0.0, 0.0).
waypoint(kitchen_door, 1.0, 0.0, 0.0).
waypoint(hall, 2.0, 0.0, 0.0).
waypoint(bedroom, 3.0, 0.0, 0.0).
