%om_still_reachable, door(door_two, closed)) :-
    route(kitchen, bedroom, _).

test(living_room_door_closed_cuts_it_off, [door(door_two, closed), fail]) :-
    route(kitchen, living_room, _).

% With the kitchen door closed, that door is the one to open.
test(kitchen_door_closed_is_the_blocker, [door(door_one, closed), true(Doors == [door_one])]) :-
    route_blockers(kitchen, bedroom, Doors).

:- end_tests(reachability).

:- begin_tests(routes).

% Kitchen to bathroom is two doors and one corridor junction: 4 edges.
test(kitchen_to_bathroom_cost, true(Cost =:= 400)) :-
    route(kitchen, bathroom, route(_, _, _, Cost)).

% The way from the bedroom to the bathroom stays in the corridor: it never
% passes through the living room or the kitchen.
test(bedroom_to_bathroom_stays_in_the_corridor) :-
    route(bedroom, bathroom, route(Path, _, _, _)),
    \+ memberchk(living_room, Path),
    \+ memberchk(kitchen, Path).

% The doors passed on the way, in order.
test(bedroom_to_bathroom_doors, true(Doors == [door_four, door_three])) :-
    route(bedroom, bathroom, route(Path, _, _, _)),
    include(door, Path, Doors).

% A door whose state the robot does not know is passed at a penalty (one
% edge, 100), not refused.
test(unknown_bedroom_door_costs_one_edge_more, [door(door_four, unknown), true(Cost =:= 800)]) :-
    rout, Where,ow(T),
    due_tasks(T, Tasks).

% On Sunday at 9:00 the video call is due as well; medication (priority 2)
% comes first.
test(sunday_medication_before_video_call,
     [time("2026-12-13T09:00"), true(Tasks == [medication, video_call])]) :-
    now(T),
    due_tasks(T, Tasks).

:- end_tests(people_and_tasks).

:- begin_tests(hazards_and_poses).

% The caretaker marked the stove and the bath step.
test(marked_hazards, set(Id-Room == [bath_step-bathroom, stove-kitchen])) :-
    hazard_zone(Id, _, Room, _, marked).

% A bag the robot saw in the corridor is a hazard there, for this test only.
test(observed_bag_in_the_corridor,
     [hazard(bag, obstacle, corridor, circle(4.0, 0.2, 0.3)), true(Origin == observed)]) :-
    hazard_zone(bag, obstacle, corridor, _, Origin).

% Every node has a pose, so every route can be driven.
test(every_node_has_a_waypoint, forall(node(N))) :-
    waypoint(N, _, _, _).

% Each room's waypoint lies in the room's region.
test(room_waypoints_inside_their_regions, forall(room(Room))) :-
    way(hazards_and_poses).

% The caretaker marked the stove and the bath step.
test(marked_hazards, set(Id-Room == [bath_step-bathroom, stove-kitchen])) :-
    hazard_zone(Id, _, Room, _, marked).

% A bag the robot saw in the corridor is a hazard there, for this test only.
test(observed_bag_in_the_corridor,
     [hazard(bag, obstacle, corridor, circle(4.0, 0.2, 0.3)), true(Origin == observed)]) :-
    hazard_zone(bag, obstacle, corridor, _, Origin).

% Every node has a pose, so every route can be driven.
test(every_node_has_a_waypoint, forall(node(N))) :-
    waypoint(N, _, _, _).

% Each room's waypoint lies in the room's region.
test(room_waypoints_inside_their_regions, forall(room(Room))) :-
    waypoint(Room, X, Y, _),
    room_at(X, Y, Room).

% Every door is wide enough for the robot (0.7 m).
test(doors_wide_enough, forall(door(D))) :-
    door_width(D, W),
    W >= 0.7.

:- end_tests(hazards_and_poses).
