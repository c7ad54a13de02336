:- use_module(hestia_tests(testing)).
:- use_module(house_tests).
:- use_module(doors).

%   results(+Text, -Results): Text as a house test file, read and run;
%   Results are Name-Status-Message in file order.
results(Text, Results) :-
    results(Text, limits(2, 1000000), Results).
results(Text, Limits, Results) :-
    with_file(Text, File,
              ( read_house_tests(File, Tests, Diags),
                assertion(\+ memberchk(diagnostic(_,_,_,error,_,_), Diags)),
                maplist([T, N-S-M]>>( run_house_test(T, Limits, R),
                                      R = result(_, _, _, N, S, M, _) ), Tests, Results) )).

result(Text, Name, Status, Message) :-
    results(Text, Rs),
    memberchk(Name-Status-Message, Rs).

%   diags(+Text, -Diags): d(Line, Col, Severity, Code) of Text's diagnostics.
diags(Text, Diags) :-
    with_file(Text, File, read_house_tests(File, _, Ds)),
    findall(d(L, C, S, Code), member(diagnostic(_, L, C, S, Code, _), Ds), Diags).

diag_message(Text, Code, Message) :-
    with_file(Text, File, read_house_tests(File, _, Ds)),
    memberchk(diagnostic(_, _, _, _, Code, Message), Ds).

with_file(Text, File, Goal) :-
    setup_call_cleanup(tmp_file_stream(text, File, Out), write(Out, Text), close(Out)),
    call_cleanup(Goal, delete_file(File)).

unit(Body, Text) :-
    format(string(Text), ":- begin_tests(u).~n~w~n:- end_tests(u).~n", [Body]).

has(Message, Part) :-
    sub_string(Message, _, _, _, Part).

:- begin_tests(house_tests, [setup(thesis_house), cleanup(reset_doors)]).

test(passing_and_failing_tests, Statuses == [ok-passed, cost-failed, no_way-passed]) :-
    unit("test(ok) :- route(kitchen, bedroom, _).
test(cost, true(Cost =< 300)) :- route(kitchen, bathroom, route(_, _, _, Cost)).
test(no_way, [door(door_four, closed), fail]) :- route(kitchen, bedroom, _).", T),
    results(T, Rs),
    findall(N-S, member(N-S-_, Rs), Statuses).

test(expected_against_got, Message == "expected Cost =< 300, got Cost = 400") :-
    unit("test(cost, true(Cost =< 300)) :- route(kitchen, bathroom, route(_, _, _, Cost)).", T),
    result(T, cost, failed, Message).

test(comparison_shorthand, Status == failed) :-
    unit("test(cost, Cost =:= 500) :- route(kitchen, bathroom, route(_, _, _, Cost)).", T),
    result(T, cost, Status, _).

test(which_goal_failed, [true(has(M, "goal 2 of 2 failed: \\+ memberchk(door_four, Path), with Path = [kitchen,"))]) :-
    unit("test(t) :- route(kitchen, bedroom, route(Path, _, _, _)), \\+ memberchk(door_four, Path).", T),
    result(T, t, failed, M).

test(route_failure_names_the_closed_door, true(has(M, "no route from kitchen to bedroom: door door_four is closed"))) :-
    unit("test(t, door(door_four, closed)) :- route(kitchen, bedroom, _).", T),
    result(T, t, failed, M).

test(fail_expected_but_succeeded, true(has(M, "expected the goal to fail, but it succeeded with R = route("))) :-
    unit("test(t, fail) :- route(kitchen, bedroom, R).", T),
    result(T, t, failed, M).

test(forall_cases, true(Rs = [all-passed-"5 cases", closed-failed-M])) :-
    unit("test(all, forall(room(R))) :- route(kitchen, R, _).
test(closed, [forall(room(R)), door(door_three, closed)]) :- route(kitchen, R, _).", T),
    results(T, Rs),
    memberchk(closed-failed-M, Rs),
    assertion(has(M, "1 of 5 cases failed, for R = bathroom")).

test(forall_without_cases_fails, true(has(M, "no solutions"))) :-
    unit("test(t, forall(room(garage))) :- true.", T),
    result(T, t, failed, M).

test(throws_and_error, Statuses == [p1-passed, p2-passed, f-failed]) :-
    unit("test(p1, error(existence_error(node, bathrom))) :- route(kitchen, bathrom, _).
test(p2, throws(error(existence_error(door, _), _))) :- door_state(dor_one, _).
test(f, error(existence_error(node, _))) :- route(kitchen, bathroom, _).", T),
    results(T, Rs),
    findall(N-S, member(N-S-_, Rs), Statuses).

test(uncaught_error_is_a_failure_with_the_message,
     true(has(M, "unknown node 'bathrom'; did you mean bathroom?"))) :-
    unit("test(t) :- route(kitchen, bathrom, _).", T),
    result(T, t, failed, M).

test(all_and_set, Statuses == [set_ok-passed, all_ok-passed, all_wrong-failed]) :-
    unit("test(set_ok, set(R == [bedroom, bathroom, kitchen, corridor, living_room])) :- room(R).
test(all_ok, all(R == [kitchen, corridor, bathroom, living_room, bedroom])) :- room(R).
test(all_wrong, all(R == [kitchen])) :- room(R).", T),
    results(T, Rs),
    findall(N-S, member(N-S-_, Rs), Statuses).

test(time_option_and_now, Rs == [at_nine-passed-"", at_noon-passed-""]) :-
    unit("test(at_nine, [time(\"2026-12-14T08:56\"), true(Tasks == [medication])]) :- now(T), due_tasks(T, Tasks).
test(at_noon, [time(date(2026,12,14)-(12:00)), true(Tasks == [])]) :- now(T), due_tasks(T, Tasks).", T),
    results(T, Rs).

test(sighting_and_hazard_options, Statuses == [seen-passed, hazard-passed]) :-
    unit("test(seen, [seen(ana, bedroom), true(R == bedroom)]) :- person_location(ana, R, _).
test(hazard, [hazard(bag, obstacle, corridor, circle(4.0, 0.2, 0.3)), true(O == observed)]) :- hazard_zone(bag, _, corridor, _, O).", T),
    results(T, Rs),
    findall(N-S, member(N-S-_, Rs), Statuses).

test(unit_options_apply_to_every_test, Statuses == [a-failed, b-failed]) :-
    T = ":- begin_tests(u, [door(door_one, closed)]).
test(a) :- route(kitchen, bedroom, _).
test(b) :- route(kitchen, bathroom, _).
:- end_tests(u).\n",
    results(T, Rs),
    findall(N-S, member(N-S-_, Rs), Statuses).

test(state_restored_after_a_test, State == open) :-
    set_door_state(door_two, open, test, 0),
    unit("test(t, door(door_two, closed)) :- door_state(door_two, closed).", T),
    result(T, t, passed, _),
    door_state(door_two, State),
    reset_doors.

test(tests_start_from_the_facts_alone, Status == passed) :-
    set_door_state(door_one, closed, test, 0),
    unit("test(t) :- route(kitchen, bedroom, _).", T),
    call_cleanup(result(T, t, Status, _), reset_doors).

test(file_access_shell_halt_and_changes_are_refused,
     Statuses == [open-failed, shell-failed, halt-failed, assert-failed, after-passed]) :-
    unit("test(open) :- open('/etc/passwd', read, _).
test(shell) :- shell('touch /tmp/hestia_house_test_pwned').
test(halt) :- halt.
test(assert) :- assertz(room(garage)).
test(after) :- route(kitchen, bedroom, _).", T),
    results(T, Rs),
    findall(N-S, member(N-S-_, Rs), Statuses),
    forall(member(N-failed-M, Rs), assertion(has(M, "not allowed: "))),
    assertion(\+ exists_file('/tmp/hestia_house_test_pwned')),
    assertion(\+ house:room(garage)).

test(catch_all_loop_is_stopped_and_the_run_goes_on, Statuses == [loop-failed, after-passed]) :-
    unit("test(loop) :- catch((repeat, fail), _, (repeat, fail)).
test(after) :- route(kitchen, bedroom, _).", T),
    results(T, limits(2, 200000), Rs),
    findall(N-S, member(N-S-_, Rs), Statuses),
    memberchk(loop-failed-M, Rs),
    assertion(has(M, "stopped: it used more than 200,000 inferences")).

test(slow_loop_is_stopped_by_its_timeout, true(has(M, "time limit of 0.2 s"))) :-
    unit("test(t, timeout(0.2)) :- catch((repeat, sleep(0.01), fail), _, (repeat, sleep(0.01), fail)).", T),
    result(T, t, failed, M).

test(unknown_predicate_with_suggestion, true(has(M, "unknown predicate rout/3; did you mean route/3"))) :-
    unit("test(t) :- rout(kitchen, bedroom, _).", T),
    result(T, t, failed, M).

test(long_values_are_shortened, true(has(M, "... (100,000 characters)"))) :-
    unit("test(t, true(A == b)) :- length(L, 100000), maplist(=(97), L), atom_codes(A, L).", T),
    result(T, t, failed, M).

test(thrown_non_error_terms, true(has(M, "it raised an error: my_ball (thrown, not an error"))) :-
    unit("test(t) :- throw(my_ball).", T),
    result(T, t, failed, M).

test(blocked_tests_do_not_run, Rs == [t-blocked-"not yet"]) :-
    unit("test(t, blocked(\"not yet\")) :- halt.", T),
    results(T, Rs).

test(goal_as_written) :-
    unit("test(t) :-\n    route(kitchen,\n          bedroom, _).   % a comment", T),
    with_file(T, F, ( read_house_tests(F, [Test], []),
                      run_house_test(Test, limits(2, 1000000), R) )),
    R = result(F, 2, u, t, passed, "", Goal),
    assertion(Goal == "route(kitchen, bedroom, _)").

% Reading: every problem at its line and column.

test(syntax_error_located, Diags == [d(2, 34, error, syntax)]) :-
    unit("test(t) :- route(kitchen, bedroom _).", T),
    diags(T, Diags).

test(directive_rejected_and_not_run, Diags == [d(1, 1, error, directive)]) :-
    T = ":- initialization(shell('touch /tmp/hestia_house_test_pwned')).\n:- begin_tests(u).\ntest(t).\n:- end_tests(u).\n",
    diags(T, Diags),
    assertion(\+ exists_file('/tmp/hestia_house_test_pwned')).

test(loading_plunit_is_a_warning, Diags == [d(1, 1, warning, declaration), d(2, 1, error, directive)]) :-
    T = ":- use_module(library(plunit)).\n:- use_module(library(process)).\n:- begin_tests(u).\ntest(t).\n:- end_tests(u).\n",
    diags(T, Diags).

test(queries_and_hiding_helpers_rejected, Codes == [helper_name, not_allowed, directive]) :-
    unit("route(a, b, c).\nhelper(X) :- assertz(room(X)).\n?- halt.", T),
    diags(T, Ds),
    findall(C, member(d(_, _, error, C), Ds), Codes).

test(helper_predicates, Rs == [doors-passed-"", wrong-failed-"expected Ds == [], got Ds = [door_one, door_four]"]) :-
    unit("doors_on_route(From, To, Doors) :-
    route(From, To, route(Path, _, _, _)),
    include(door, Path, Doors).
test(doors, true(Ds == [door_one, door_four])) :- doors_on_route(kitchen, bedroom, Ds).
test(wrong, true(Ds == [])) :- doors_on_route(kitchen, bedroom, Ds).", T),
    results(T, Rs).

test(helper_with_side_effects_is_refused, true(has(M, "not allowed: shell/2"))) :-
    unit("sneaky :- shell('touch /tmp/hestia_house_test_pwned').\ntest(t) :- sneaky.", T),
    result(T, t, failed, M),
    assertion(\+ exists_file('/tmp/hestia_house_test_pwned')).

% Fuzz finding 15: library(sandbox) never ends on a helper whose format
% text is only partly given; the check runs under the test's time limit
% and the test fails as not allowed, soon.
test(helper_the_sandbox_cannot_decide_is_refused_in_time, true(Secs-Found == fast-true)) :-
    unit("stuck :- T = _, format([97|T], []).\ntest(t) :- stuck.", T),
    get_time(T0),
    results(T, limits(0.3, 1000000), [t-failed-M]),
    get_time(T1),
    ( T1 - T0 < 2.0 -> Secs = fast ; Secs = T1 - T0 ),
    ( has(M, "could not tell within 0.3 s") -> Found = true ; Found = M ).

test(helpers_do_not_outlive_the_test, true(\+ current_predicate(_:my_helper_xyz/0))) :-
    unit("my_helper_xyz.\ntest(t) :- my_helper_xyz.", T),
    result(T, t, passed, _).

test(file_without_tests_is_a_warning, Diags == [d(1, 1, warning, no_tests)]) :-
    diags("% nothing yet\n", Diags).

test(test_outside_a_unit, Diags == [d(1, 1, error, no_unit)]) :-
    diags("test(t) :- true.\n", Diags).

test(unclosed_and_mismatched_units, Codes == [unclosed_unit, unit_mismatch]) :-
    diags(":- begin_tests(a).\ntest(t).\n:- end_tests(b).\n", Ds),
    findall(C, member(d(_, _, error, C), Ds), Codes).

test(nested_unit, Codes == [nested_unit]) :-
    diags(":- begin_tests(a).\n:- begin_tests(b).\n:- end_tests(a).\n", Ds),
    findall(C, member(d(_, _, error, C), Ds), Codes).

test(bad_unit_option_keeps_the_unit_open, Codes == [unit_option]) :-
    diags(":- begin_tests(u, [bogus]).\ntest(t).\n:- end_tests(u).\n", Ds),
    findall(C, member(d(_, _, error, C), Ds), Codes).

test(duplicate_test_name, Diags == [d(3, 6, error, duplicate_test)]) :-
    unit("test(t).\ntest(t).", T),
    diags(T, Diags).

test(unknown_option_at_its_column, Diags == [d(2, 16, error, option)]) :-
    unit("test(t, [fail, foo(1)]) :- true.", T),
    diags(T, Diags).

test(two_expectations, Diags == [d(2, 16, error, option)]) :-
    unit("test(t, [fail, true]) :- true.", T),
    diags(T, Diags).

test(unknown_door_in_setup_with_suggestion, true(has(M, "unknown door 'dor_one'; did you mean door_one?"))) :-
    unit("test(t, door(dor_one, closed)).", T),
    diag_message(T, setup, M).

test(bad_door_state_and_time, Codes == [setup, setup]) :-
    unit("test(a, door(door_one, ajar)).\ntest(b, time(\"next tuesday\")).", T),
    diags(T, Ds),
    findall(C, member(d(_, _, error, C), Ds), Codes).

test(setup_goals_are_not_run, Codes == [option]) :-
    unit("test(t, setup(shell('touch /tmp/hestia_house_test_pwned'))).", T),
    diags(T, Ds),
    findall(C, member(d(_, _, error, C), Ds), Codes),
    assertion(\+ exists_file('/tmp/hestia_house_test_pwned')).

test(singleton_is_a_warning, Diags == [d(2, 1, warning, singleton)]) :-
    unit("test(t) :- route(kitchen, bedroom, Route).", T),
    diags(T, Diags).

test(missing_file, Codes == [no_file]) :-
    read_house_tests('/nonexistent/house.plt', _, Ds),
    findall(C, member(diagnostic(_, _, _, error, C, _), Ds), Codes).

:- end_tests(house_tests).
