% the kitchen region pasted from another room, so its waypoint lies outside (warning only)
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
region(kitchen, [point(5.0, 5.0), point(6.0, 5.0), point(6.0, 6.0), point(5.0, 6.0)]).
