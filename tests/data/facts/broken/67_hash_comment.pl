% a comment written with # as in a shell script, before the hall's waypoint
room(kitchen).
room(bedroom).
door(kitchen_door).
interior(hall).

connection(kitchen, kitchen_door, east, 100).
connection(kitchen_door, hall, east, 100).
connection(hall, bedroom, east, 100).

waypoint(kitchen, 0.0, 0.0, 0.0).
waypoint(kitchen_door, 1.0, 0.0, 0.0).
# the hall: measured on Monday
waypoint(hall, 2.0, 0.0, 0.0).
waypoint(bedroom, 3.0, 0.0, 0.0).
