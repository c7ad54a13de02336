% The AWS RoboMaker small house (aws-robomaker-small-house-world,
% small_house.world and its map): rooms, doors and waypoints taken from the
% world's model and light poses. See README.md beside this file.
%
% Map frame: that of map.yaml (ROS REP-103: x east, y north, metres; yaw
% in radians). Waypoints are the model poses, moved onto free floor of
% map.pgm where the pose itself is on furniture or a wall (each move is
% noted), with at least 0.30 m clearance (the default robot radius is 0.25).
% Directions: the dominant axis of the displacement from A to B. Costs:
% the straight-line distance in centimetres, rounded.
%
% The front door (Door_01_001 at (6.001, -5.549)) leads outside the mapped
% area, so it is not a node. Plan with:
%   hestia plan bedroom kitchen --facts examples/aws_small_house/house.pl

% The occupancy map, relative to this file.
map('map.yaml').

% Rooms: one per ceiling light name (LivingRoom has two lights: the second is an interior node)
room(bedroom).
room(living_room).
room(kitchen).

% Doors: the folding doors between the rooms
door(folding_door_01_001).
door(folding_door_01_002).
door(folding_door_02_001).
door(folding_door_02_002).

% Interior nodes
interior(living_room_south).

% connection(From, To, Direction, Cost): Table 4.1 steps room-door cd,
% door-interior cd, interior-room fc.
connection(bedroom, folding_door_01_001, east, 410).
connection(folding_door_01_001, living_room, north, 536).
connection(bedroom, folding_door_01_002, east, 434).
connection(folding_door_01_002, living_room_south, east, 390).
connection(living_room_south, living_room, north, 520).
connection(living_room, folding_door_02_001, east, 431).
connection(folding_door_02_001, kitchen, south, 452).
connection(living_room_south, folding_door_02_002, east, 477).
connection(folding_door_02_002, kitchen, east, 386).

% waypoint(Node, X, Y, Yaw), with where each comes from.
waypoint(bedroom,              -6.45,  -0.69, 0.0000).  % BedRoom_CeilingLight_0 (-6.451, -0.692)
waypoint(living_room,           1.19,   4.16, 0.0000).  % LivingRoom_CeilingLight_0 (1.194, 4.156)
waypoint(kitchen,               7.86,  -1.59, 0.0000).  % Kitchen_CeilingLight_0 (7.858, -1.591)
waypoint(living_room_south,     1.19,  -1.04, 0.0000).  % LivingRoom_CeilingLight_1 (1.194, -1.590), moved 0.55 m north off the coffee table
waypoint(folding_door_01_001,  -2.46,   0.24, 0.0000).  % FoldingDoor_01_001 (-2.461, 1.844), moved 1.60 m south along the wall into the doorway
waypoint(folding_door_01_002,  -2.46,  -2.40, 0.0000).  % FoldingDoor_01_002 (-2.461, -4.053), moved 1.65 m north along the wall into the doorway
waypoint(folding_door_02_001,   4.67,   1.61, 3.1416).  % FoldingDoor_02_001 (4.674, 2.465), moved 0.85 m south along the wall into the opening
waypoint(folding_door_02_002,   4.89,  -4.05, 0.0000).  % FoldingDoor_02_002 (4.891, -4.850), moved 0.80 m north along the wall into the opening

% The cooking bench (CookingBench_01_001 at (9.038, -3.351), with its
% range hood): the robot keeps clear of the hob.
hazard(hob, stove, kitchen, circle(8.45, -3.35, 0.35)).
