:- use_module(hestia_tests(testing)).

:- begin_tests(doors, [setup(thesis_house), cleanup(reset_doors)]).

test(default_open, S == open) :-
    door_state(door_two, S).

test(all_doors_listed, Doors == [door_four, door_one, door_three, door_two]) :-
    findall(D, door_state(D, _), Doors).

test(set_and_read, [S == closed, cleanup(reset_doors)]) :-
    set_door_state(door_one, closed),
    door_state(door_one, S).

test(last_write_wins, [S == unknown, cleanup(reset_doors)]) :-
    set_door_state(door_one, closed),
    set_door_state(door_one, unknown),
    door_state(door_one, S).

test(one_state_per_door, [N == 1, cleanup(reset_doors)]) :-
    set_door_state(door_one, closed),
    set_door_state(door_one, open),
    aggregate_all(count, doors:state(door_one, _), N).

test(bad_state, error(domain_error(door_state, ajar))) :-
    set_door_state(door_one, ajar).

test(not_a_door, error(existence_error(door, kitchen))) :-
    set_door_state(kitchen, closed).

test(not_a_door_query, error(existence_error(door, kitchen))) :-
    door_state(kitchen, _).

test(source_and_time, [S-Src-T == closed-cli-12.5, cleanup(reset_doors)]) :-
    set_door_state(door_one, closed, cli, 12.5),
    door_state(door_one, S, Src, T).

test(default_source, Src == default) :-
    door_state(door_two, _, Src, _).

test(non_open, [Pairs == [door_two-unknown], cleanup(reset_doors)]) :-
    set_door_state(door_one, open),
    set_door_state(door_two, unknown),
    non_open_doors(Pairs).

:- end_tests(doors).

:- begin_tests(doors_initial, [ setup(load_test_house("room(a). room(b). door(d).\n\c
                                                      connection(a, d, east, 1).\n\c
                                                      connection(d, b, east, 1).\n\c
                                                      closed(d).\n")),
                                cleanup(thesis_house) ]).

test(closed_fact_gives_closed, S-Src == closed-facts) :-
    door_state(d, S, Src, _).

test(robot_overrides_fact, [S == open, cleanup(reset_doors)]) :-
    set_door_state(d, open),
    door_state(d, S).

test(closed_fact_blocks_route, fail) :-
    route(a, b, _).

:- end_tests(doors_initial).
