:- use_module(hestia_tests(testing)).
:- use_module(house_test_reader).

% The reader on its own: test descriptions with positions, nothing run.
% (house_tests.plt tests reading and running together.)

read_text(Text, Tests, Diags) :-
    setup_call_cleanup(tmp_file_stream(text, File, Out), write(Out, Text), close(Out)),
    call_cleanup(read_house_tests(File, Tests, Diags), delete_file(File)).

:- begin_tests(house_test_reader, [setup(thesis_house), cleanup(clear_robot_state)]).

test(descriptions_with_positions, Found == [u-a-2, u-b-3]) :-
    read_text(":- begin_tests(u).\ntest(a) :- room(kitchen).\ntest(b, fail) :- room(nowhere).\n:- end_tests(u).\n",
              Tests, Diags),
    assertion(Diags == []),
    findall(U-N-L, member(house_test(_, L, U, N, _, _, _, _, _), Tests), Found).

test(reading_runs_nothing, Door == open) :-
    read_text(":- begin_tests(u, [door(door_one, closed)]).\ntest(a).\n:- end_tests(u).\n", _, Diags),
    assertion(Diags == []),
    door_state(door_one, Door).

test(helper_changing_the_database_refused_when_read, Codes == [not_allowed]) :-
    read_text(":- begin_tests(u).\nhelper :- assertz(room(x)).\ntest(a) :- helper.\n:- end_tests(u).\n", _, Diags),
    findall(C, member(diagnostic(_, _, _, error, C, _), Diags), Codes).

test(unknown_door_in_setup, [true(sub_string(M, _, _, _, "unknown door 'door_on'"))]) :-
    read_text(":- begin_tests(u).\ntest(a, [door(door_on, closed)]).\n:- end_tests(u).\n", _, Diags),
    memberchk(diagnostic(_, 2, _, error, _, M), Diags).

test(options_documented, [true(Count > 10)]) :-
    aggregate_all(count, house_test_option(_, _), Count).

% Fuzz finding 17: a variable among a test's goals made the reader recurse
% until the stacks ran out (9 s); it is a not_a_goal error at the variable.
test(variable_goal_is_not_a_goal, L-C-Code-Named == 2-40-not_a_goal-true) :-
    read_text(":- begin_tests(u).\ntest(a) :- route(kitchen, bedroom, _), Where.\n:- end_tests(u).\n", _, Diags),
    Diags = [diagnostic(_, L, C, error, Code, M)],
    ( sub_string(M, 0, _, _, "Where is a variable") -> Named = true ; Named = M ).

:- end_tests(house_test_reader).
