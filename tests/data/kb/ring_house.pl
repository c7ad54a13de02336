% Test house for tests/kb: the thesis house (facts/thesis_house.pl) plus two
% more doors between the kitchen and the bathroom, so that routes have
% alternatives. Kitchen to bathroom:
%   kitchen, door_five, bathroom         cost 200 (door_five sorts first)
%   kitchen, door_six, bathroom          cost 200 (same cost, same steps)
%   kitchen, door_one, interior_corridor_one, door_three, bathroom  cost 400
room(kitchen).
room(corridor).
room(bathroom).
room(living_room).
room(bedroom).

door(door_one).
door(door_two).
door(door_three).
door(door_four).
door(door_five).
door(door_six).

interior(interior_corridor_one).
interior(interior_corridor_two).
interior(interior_corridor_three).

connection(kitchen, door_one, east, 100).
connection(door_one, interior_corridor_one, east, 100).
connection(interior_corridor_one, door_three, south, 100).
connection(door_three, bathroom, south, 100).
connection(interior_corridor_one, corridor, east, 100).
connection(corridor, interior_corridor_two, east, 100).
connection(interior_corridor_two, door_two, north, 100).
connection(door_two, living_room, north, 100).
connection(interior_corridor_two, interior_corridor_three, east, 100).
connection(interior_corridor_three, door_four, south, 100).
connection(door_four, bedroom, south, 100).
connection(kitchen, door_six, south, 100).
connection(door_six, bathroom, east, 100).
connection(kitchen, door_five, south, 100).
connection(door_five, bathroom, east, 100).

% waypoint(Node, X, Y, Yaw): the thesis house's invented layout, and the
% two extra doors south of the kitchen.
waypoint(kitchen,                 -2.0,  0.0,  3.1416).
waypoint(door_one,                 0.0,  0.0,  0.0).
waypoint(interior_corridor_one,    1.5,  0.0,  0.0).
waypoint(door_three,               1.5, -1.0, -1.5708).
waypoint(bathroom,                 1.5, -2.8, -1.5708).
waypoint(corridor,                 3.8,  0.0,  0.0).
waypoint(interior_corridor_two,    6.0,  0.0,  0.0).
waypoint(door_two,                 6.0,  1.0,  1.5708).
waypoint(living_room,              6.0,  3.5,  1.5708).
waypoint(interior_corridor_three,  8.5,  0.0,  0.0).
waypoint(door_four,                8.5, -1.0, -1.5708).
waypoint(bedroom,                  8.5, -3.0, -1.5708).
waypoint(door_five,               -1.0, -2.0, -1.5708).
waypoint(door_six,                -2.0, -2.0, -1.5708).
