:- use_module(hestia_tests(testing)).

:- begin_tests(waypoints, [setup(thesis_house), cleanup(reset_doors)]).

test(nodes_follow_route, Nodes == [kitchen, door_one, interior_corridor_one, door_three, bathroom]) :-
    route_poses(kitchen, bathroom, Poses),
    findall(N, member(pose(N, _, _, _), Poses), Nodes).

test(first_faces_next, Yaw =:= 0.0) :-
    route_poses(kitchen, bathroom, [pose(kitchen, _, _, Yaw)|_]).

test(turn_south_at_junction, true(abs(Yaw + pi/2) < 1.0e-9)) :-
    route_poses(kitchen, bathroom, Poses),
    memberchk(pose(interior_corridor_one, _, _, Yaw), Poses).

test(last_keeps_node_yaw, Yaw == -1.5708) :-
    route_poses(kitchen, bathroom, Poses),
    last(Poses, pose(bathroom, _, _, Yaw)).

test(reverse_faces_west, true(abs(abs(Yaw) - pi) < 1.0e-9)) :-
    route_poses(door_one, kitchen, [pose(door_one, _, _, Yaw)|_]).

test(no_route, [fail, cleanup(reset_doors)]) :-
    set_door_state(door_one, closed),
    route_poses(living_room, kitchen, _).

test(missing_waypoint, error(existence_error(waypoint, b))) :-
    load_test_house("room(a). room(b). door(d). connection(a, d, east, 1). connection(d, b, east, 1).
                     waypoint(a, 0, 0, 0). waypoint(d, 1, 0, 0)."),
    route_poses(a, b, _).

:- end_tests(waypoints).
