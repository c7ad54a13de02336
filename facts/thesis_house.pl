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
