% Rule unit tests for the AWS RoboMaker small house (house.pl, beside this
% file). Run them with:  hestia test examples/aws_small_house/house.plt
% How to write them: docs/house-tests.md.

:- begin_tests(reachability).

% With every folding door open, every room is reachable from the kitchen
% and the kitchen from every room.
test(every_room_from_the_kitchen, forall(room(Room))) :-
    route(kitchen, Room, _).

test(kitchen_from_every_room, forall(room(Room))) :-
    route(Room, kitchen, _).

% The bedroom has two doors: either one alone keeps it connected.
test(bedroom_north_door_closed, door(folding_door_01_001, closed)) :-
    route(bedroom, living_room, _).

test(bedroom_south_door_closed, door(folding_door_01_002, closed)) :-
    route(bedroom, kitchen, _).

% Both closed, the bedroom is cut off, and opening the south one (the
% cheaper way) is what the robot asks for.
test(bedroom_cut_off, [door(folding_door_01_001, closed), door(folding_door_01_002, closed), fail]) :-
    route(bedroom, kitchen, _).

test(bedroom_blocker_is_the_south_door,
     [ door(folding_door_01_001, closed), door(folding_door_01_002, closed),
       true(Doors == [folding_door_01_002]) ]) :-
    route_blockers(bedroom, kitchen, Doors).

:- end_tests(reachability).

:- begin_tests(routes).

% Bedroom to kitchen goes south of the coffee table: through the bedroom's
% south door and the kitchen's south opening, 16.87 m of edges.
test(bedroom_to_kitchen_goes_south, true(Path == [bedroom, folding_door_01_002, living_room_south,
                                                   folding_door_02_002, kitchen])) :-
    route(bedroom, kitchen, route(Path, _, _, _)).

test(bedroom_to_kitchen_cost, true(Cost =< 1700)) :-
    route(bedroom, kitchen, route(_, _, _, Cost)).

% With the south opening closed, the way round through the living room is
% found, and it is longer.
test(kitchen_south_opening_closed_longer_way,
     [door(folding_door_02_002, closed), true(Cost > 1700)]) :-
    route(bedroom, kitchen, route(Path, _, _, Cost)),
    memberchk(folding_door_02_001, Path).

% A route never passes the hob's room on its way elsewhere.
test(living_room_to_bedroom_avoids_the_kitchen) :-
    route(living_room, bedroom, route(Path, _, _, _)),
    \+ memberchk(kitchen, Path).

:- end_tests(routes).

:- begin_tests(poses_and_hazards).

% Every node has a pose on the map, so every route can be driven.
test(every_node_has_a_waypoint, forall(node(N))) :-
    waypoint(N, _, _, _).

% A route from the bedroom to the kitchen becomes one pose per node.
test(bedroom_to_kitchen_poses, true(N =:= 5)) :-
    route_poses(bedroom, kitchen, Poses),
    length(Poses, N).

% The hob is the one marked hazard, in the kitchen.
test(the_hob_is_in_the_kitchen, all(Id-Room == [hob-kitchen])) :-
    hazard_zone(Id, stove, Room, _, marked).

% The house names its occupancy map, for hestia plan.
test(the_house_has_a_map) :-
    map(_).

:- end_tests(poses_and_hazards).
