:- use_module(hestia_tests(testing)).

:- begin_tests(limited_call, [setup(thesis_house)]).

test(sandbox_refuses_unqualified_retract, error(permission_error(modify, database, _))) :-
    limited_call(retract(room(kitchen)), limits(1, 100000, true)).

test(sandbox_refuses_hidden_assert, error(permission_error(modify, database, _))) :-
    limited_call((G = assertz(room(x)), call(G)), limits(1, 100000, true)).

test(sandbox_allows_reads, N == 12) :-
    limited_call(aggregate_all(count, node(_), N), limits(1, 1000000, true)).

% --- limits that a goal cannot escape ------------------------------------

% Run Goal under Limits; Outcome is the formal error name, or yes/no;
% Secs the wall time it took.
limited_outcome(Goal, Limits, Outcome, Secs) :-
    get_time(T0),
    catch(( limited_call(Goal, Limits) -> Outcome = yes ; Outcome = no ),
          E,
          ( E = error(F, _), callable(F) -> functor(F, Outcome, _) ; Outcome = E )),
    get_time(T1),
    Secs is T1 - T0.

no_worker_left :-
    thread_self(Me),
    \+ ( thread_property(T, status(_)), T \== Me, T \== gc,
         \+ thread_property(T, alias(_)) ).

test(all_solutions_in_order, Xs == [a, b, c]) :-
    findall(X, limited_call(member(X, [a, b, c]), limits(1, 100000, true)), Xs).

test(cut_stops_the_worker, X-Left == a-true) :-
    once(limited_call(member(X, [a, b, c]), limits(1, 100000, true))),
    ( no_worker_left -> Left = true ; Left = false ).

test(failure_is_failure, fail) :-
    limited_call(member(_, []), limits(1, 100000, true)).

test(error_is_rethrown, error(existence_error(node, nowhere))) :-
    limited_call(route(nowhere, kitchen, _), limits(1, 1000000, true)).

test(catch_all_loop_stopped_by_time, [Outcome-Fast == time_limit_exceeded-true]) :-
    limited_outcome((repeat, catch((repeat, fail), _, true), fail),
                    limits(0.5, 0, true), Outcome, Secs),
    ( Secs < 1.0 -> Fast = true ; Fast = Secs ).

test(catch_all_loop_stopped_by_inferences, [Outcome-Fast == resource_error-true]) :-
    limited_outcome((repeat, catch((repeat, fail), _, true), fail),
                    limits(0, 2000000, true), Outcome, Secs),
    ( Secs < 2.0 -> Fast = true ; Fast = Secs ).

test(looping_recovery_stopped, [Outcome-Fast == time_limit_exceeded-true]) :-
    limited_outcome(catch((repeat, fail), _, (repeat, fail)),
                    limits(0.5, 0, true), Outcome, Secs),
    ( Secs < 1.0 -> Fast = true ; Fast = Secs ).

test(nested_looping_recoveries_stopped, [Outcome-Fast == time_limit_exceeded-true]) :-
    limited_outcome(catch(catch(catch((repeat, fail), _, (repeat, fail)), _, (repeat, fail)),
                          _, (repeat, fail)),
                    limits(0.5, 0, true), Outcome, Secs),
    ( Secs < 1.5 -> Fast = true ; Fast = Secs ).

test(stack_limit, Outcome == resource_error) :-
    limited_outcome(length(_, 100000000), limits(5, 0, true, 16000000), Outcome, _).

% A huge answer of a query is refused in the worker, quickly, before any
% copy; one just under the limit comes back whole; limited_call/2 (house
% tests, whose answers stay in Prolog) has no answer limit.
test(huge_answer_refused, [Outcome-Fast == answer_size-true]) :-
    get_time(T0),
    catch(( limited_query(length(_, 1000000), limits(5, 100000, true)), Outcome = none ),
          error(resource_error(R), _), Outcome = R),
    get_time(T1),
    ( T1 - T0 < 1.0 -> Fast = true ; Fast = T1 - T0 ).

test(answer_under_the_limit_comes_back, N == 80000) :-
    limited_query(length(L, 80000), limits(5, 100000, true)),
    length(L, N).

test(limited_call_has_no_answer_limit, N == 1000000) :-
    limited_call(length(L, 1000000), limits(5, 100000, true)),
    length(L, N).

test(answer_limit_of_limits_5, error(resource_error(answer_size))) :-
    limited_call(length(_, 1000), limits(5, 0, false, 0, 100)).

% The caller's pauses between solutions (0.8 s in all) do not count
% against the goal's 0.5 s; the goal's own time after backtracking does.
test(pause_between_solutions_is_not_the_goals, Xs == [a, b, c]) :-
    findall(X, ( limited_call(member(X, [a, b, c]), limits(0.5, 0, true)), sleep(0.4) ), Xs).

test(time_covers_backtracking, throws(time_limit_exceeded)) :-
    findall(X, ( limited_call(( member(X, [a, b]), ( X == b -> repeat, fail ; true ) ),
                              limits(0.3, 0, false)),
                 sleep(0.4) ), _).

test(swallowed_inference_limit_still_reported, error(resource_error(inferences))) :-
    limited_call((catch(repeat, _, true), fail), limits(0, 100000, true)).

test(no_library_loading, error(permission_error(modify, database, _))) :-
    limited_call(use_module(library(process)), limits(1, 100000, true)).

test(goal_output_is_discarded, Out == "") :-
    with_output_to(string(Out),
                   limited_call(format("spoofed~n"), limits(1, 100000, true))).

test(sandbox_still_refuses_halt, error(permission_error(_, _, _))) :-
    limited_call(halt, limits(1, 1000, true)).

% format/2 with a huge column sees the abort only when it returns: the
% caller must not wait for that; a reaper thread cleans up later.
test(busy_builtin_does_not_hold_the_caller, [Outcome-Fast-Left == time_limit_exceeded-true-true]) :-
    limited_outcome(format("~*c", [400000000, 0'x]), limits(0.2, 0, true), Outcome, Secs),
    ( Secs < 0.8 -> Fast = true ; Fast = Secs ),
    ( between(1, 200, _), ( no_worker_left -> true ; sleep(0.1), fail ) -> Left = true ; Left = false ).

test(no_threads_left_after_limits, Left == true) :-
    limited_outcome((repeat, fail), limits(0.1, 0, true), _, _),
    ( no_worker_left -> Left = true ; Left = false ).

% Fuzz finding 15: library(sandbox) of SWI-Prolog 9.0.4 never ends on a
% format text that is only partly given. In the goal itself it is
% refused at once; inside a predicate the goal calls, when the check's
% time (the goal's own) runs out, and the worker is stopped.
test(partial_format_text_refused_at_once, [Outcome-Fast == instantiation_error-true]) :-
    limited_outcome(format("~w~r"*[_]), limits(1, 0, true), Outcome, Secs),
    ( Secs < 0.5 -> Fast = true ; Fast = Secs ).

test(partial_format_text_in_format_3, error(instantiation_error)) :-
    limited_call(format(atom(_), [0'a|_], []), limits(1, 0, true)).

test(sandbox_check_that_does_not_end_is_refused, [Outcome-Fast-Left == permission_error-true-true]) :-
    limited_outcome(sandbox_never_decides, limits(0.3, 0, true), Outcome, Secs),
    ( Secs < 1.5 -> Fast = true ; Fast = Secs ),
    ( between(1, 200, _), ( no_worker_left -> true ; sleep(0.1), fail ) -> Left = true ; Left = false ).

test(check_read_only_is_bounded_too, error(permission_error(call, sandboxed, _))) :-
    check_read_only(sandbox_never_decides, 0.2).

test(full_format_text_still_allowed, Out == "") :-
    with_output_to(string(Out), limited_call(format("~w ~a~n", [x, y]), limits(1, 0, true))).

% The worker's null and string streams are freed with it: SWI-Prolog
% 9.0.4 kept every closed stream that was still a thread's user_output
% (about 560 bytes a worker, two workers a sandboxed query: 5.6 MB over
% these 5 000 calls). The resident size may still move with the
% allocator; 3 MB leaves room for that and none for the leak. Not under a
% sanitizer, whose quarantine holds freed memory back (200 MB here).
test(workers_leave_no_memory_behind,
     [ condition(current_prolog_flag(hestia_sanitized, false)),
       true(Grew < 3000)
     ]) :-
    forall(between(1, 1000, _), limited_call(true, limits(1, 0, true))),
    garbage_collect, garbage_collect_atoms,
    resident_kb(Before),
    forall(between(1, 5000, _), limited_call(true, limits(1, 0, true))),
    garbage_collect, garbage_collect_atoms,
    resident_kb(After),
    Grew is After - Before.

:- end_tests(limited_call).

resident_kb(KB) :-
    read_file_to_string('/proc/self/status', Status, []),
    split_string(Status, "\n", "", Lines),
    member(Line, Lines),
    string_concat("VmRSS:", Rest, Line),
    !,
    split_string(Rest, " \t", " \t", Parts),
    exclude(==(""), Parts, [N|_]),
    number_string(KB, N).

% A predicate whose body library(sandbox) cannot finish checking (the
% format text is a partial list); never called.
sandbox_never_decides :-
    Tail = _,
    format([0'a|Tail], []).

