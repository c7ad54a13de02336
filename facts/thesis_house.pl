% The test house of the thesis (Cruz et al., Universidad de Alicante 2021,
% section 4.4.4.1): node types from Source Code 4.3, connections from
% Source Code 4.4. Node numbers in the comments are those of Figure 4.22.
%
% Costs are the thesis's (100 per edge, no unit given). Each connection is
% written once; the rules use it both ways with the direction reversed.

% Rooms (nodes 1-5)
room(kitchen).
room(corridor).
room(bathroom).
room(living_room).
room(bedroom).          % the thesis prints `room-bedroom)`, a typo

% Doors (nodes 6-9)
door(door_one).
door(door_two).
door(door_three).
door(door_four).

% Interior nodes: where ways join inside a tagged room (nodes 10-12)
interior(interior_corridor_one).
interior(interior_corridor_two).
interior(interior_corridor_three).

% connection(From, To, Direction, Cost): Direction is the heading from
% From to To.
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

% ---------------------------------------------------------------------------
% Metric layout. The thesis gives no coordinates (its Figure 4.23 is a
% gmapping map without a scale), so these are INVENTED, plausible values
% that agree with the directions above: map frame as in ROS REP-103 (x east,
% y north, metres; yaw in radians, counter-clockwise from east). The
% corridor runs east along y = 0; the kitchen is at its west end, the
% living room north of it, the bathroom and the bedroom south.

% waypoint(Node, X, Y, Yaw): where the robot stands at a node, and facing.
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

% region(Room, Polygon): each room's floor, vertices counter-clockwise.
region(kitchen,     [point(-4.0, -2.5), point(0.0, -2.5), point(0.0, 2.5), point(-4.0, 2.5)]).
region(corridor,    [point(0.0, -1.0), point(10.5, -1.0), point(10.5, 1.0), point(0.0, 1.0)]).
region(bathroom,    [point(0.0, -4.5), point(3.5, -4.5), point(3.5, -1.0), point(0.0, -1.0)]).
region(living_room, [point(3.5, 1.0), point(10.5, 1.0), point(10.5, 6.0), point(3.5, 6.0)]).
region(bedroom,     [point(6.5, -5.0), point(10.5, -5.0), point(10.5, -1.0), point(6.5, -1.0)]).

% door_width(Door, Metres): the clear opening of each doorway.
door_width(door_one,   0.90).
door_width(door_two,   0.90).
door_width(door_three, 0.80).
door_width(door_four,  0.80).

% hazard(Id, Kind, Room, Shape): static hazards a caretaker marked.
hazard(stove, stove, kitchen, circle(-3.4, 2.0, 0.45)).
hazard(bath_step, step, bathroom,
       polygon([point(2.6, -4.5), point(3.5, -4.5), point(3.5, -3.6), point(2.6, -3.6)])).

% person(Id, Name) and default_room(Person, Room): who lives here.
person(ana, "Ana").
default_room(ana, living_room).

% Ana's day (times UTC). task(Id, Person, Activity, Room, Schedule).
task(medication, ana, medication, kitchen, daily(9:00)).
task_reminder(medication, 5).
task_priority(medication, 2).
task(video_call, ana, video_call, living_room, weekly([sun], 9:00)).
task_priority(video_call, 1).
task(walk, ana, walk, corridor, daily(11:00)).
task_duration(walk, 30).
task(lunch, ana, lunch, living_room, daily(13:00)).
task_duration(lunch, 45).
