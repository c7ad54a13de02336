:- use_module(hestia_tests(testing)).

:- begin_tests(actions, [setup(thesis_house)]).

% Table 4.1, row by row.
test(table_4_1, Rows == [ [cd, cd, nd, fc],
                          [cd, fc, fc, cd],
                          [nd, fc, fc, nd],
                          [fc, cd, nd, fc] ]) :-
    Types = [room, door, cross, interior],
    findall(Row,
            ( member(From, Types),
              findall(A, ( member(To, Types), transition(From, To, A) ), Row)
            ),
            Rows).

test(symmetric, fail) :-
    transition(A, B, X),
    transition(B, A, Y),
    X \== Y.

test(complete, Count == 16) :-
    aggregate_all(count, transition(_, _, _), Count).

test(room_door, A == cd) :-
    step_action(kitchen, door_one, A).

test(door_interior, A == cd) :-
    step_action(door_one, interior_corridor_one, A).

test(interior_room, A == fc) :-
    step_action(interior_corridor_one, corridor, A).

test(untyped_node, fail) :-
    step_action(kitchen, garage, _).

:- end_tests(actions).

:- begin_tests(actions_nd, [ setup(load_test_house("room(hall). cross(junction). door(d1). interior(i1).\n\c
                                                  connection(hall, d1, east, 1).\n\c
                                                  connection(d1, junction, east, 1).\n\c
                                                  connection(junction, i1, east, 1).\n")),
                             cleanup(thesis_house) ]).

test(room_cross_not_allowed, fail) :-
    step_action(hall, junction, _).

test(cross_interior_not_allowed, fail) :-
    step_action(junction, i1, _).

test(door_cross, A == fc) :-
    step_action(d1, junction, A).

% An ND step is not an edge of any route: junction -> i1 is cross ->
% interior, so i1 cannot be reached.
test(nd_blocks_route, fail) :-
    route(hall, i1, _).

test(nd_not_reachable, Nodes == [d1, hall, junction]) :-
    reachable(hall, Nodes).

:- end_tests(actions_nd).
