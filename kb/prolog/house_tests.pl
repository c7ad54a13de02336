:- module(house_tests,
          [ run_house_test/3,           % +Test, +Limits, -Result
            house_test_results/3,       % +File, +Limits, -Result
            house_test_results/4,       % +File, +Limits, +Only, -Result
            now/1                       % -Time
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(occurs)).
:- use_module(topology).
:- use_module(doors).
:- use_module(hazards).
:- use_module(people).
:- use_module(robot_state).
:- use_module(limited_call).
:- reexport(house_test_reader, [read_house_tests/3, house_test_option/2]).
:- use_module(house_test_messages).

/** <module> Running house tests

Runs the tests that house_test_reader.pl read from a house test file
(`*.plt` beside a house's facts; docs/house-tests.md describes the
format), one by one, and reports each as passed, failed or blocked with
what was expected and what was got. Test bodies and the goals in
options are the one place where caretaker-written code runs, and they
run as console goals do: read-only (limited_call:check_read_only/1: no
files, shell, halt, or changes), in a thread of their own under a time
and an inference limit (limited_call:limited_call/2), so a test that
loops or catches everything is stopped, reported as failed, and the run
goes on.

Every test starts from the facts alone: the robot-set state
(robot_state.pl: door states, observed hazards, sightings and enrolled
people, mapped objects) is saved and cleared before it and restored
after it. Its options may set some for its own run
(house_test_option/2 lists them). Nothing here touches the state store.

```
?- house_test_results('facts/thesis_house.plt', limits(5, 1000000), R).
```
*/

:- dynamic test_time/1.

%!  now(-Time) is det.
%
%   Time is the time of the house test being run, if it set one with
%   the option time(T), else the current time: seconds since the Unix
%   epoch, UTC. Task rules take the time as an argument
%   (`now(T), due_tasks(T, Tasks)`), so a test that sets it is the same
%   every day.

now(Time) :-
    (   test_time(T)
    ->  Time = T
    ;   get_time(Time)
    ).

max_forall_cases(1000).

                 /*******************************
                 *            RUNNING           *
                 *******************************/

%!  run_house_test(+Test, +Limits, -Result) is det.
%
%   Run one test read by read_house_tests/3. Limits is limits(Seconds,
%   Inferences): per run of the body (per case of a forall/1 test); the
%   test's timeout/1 replaces Seconds. Result is
%   result(File, Line, Unit, Name, Status, Message, Goal): Status is
%   `passed`, `failed` or `blocked`; Message says what was expected and
%   what was got ("" when passed); Goal is the test's body as written.
%   The robot-set state (robot_state.pl) is cleared for the test, set by
%   its options, and restored after it.

run_house_test(Test, Limits, Result) :-
    Test = house_test(File, Line, Unit, Name, Spec, _, _, source(Goal, _, _), Helpers),
    Result = result(File, Line, Unit, Name, Status, Message, Goal),
    Spec = spec(_, Setup, _, Timeout, Blocked),
    (   Blocked \== none
    ->  Status = blocked,
        format(string(Message), "~w", [Blocked])
    ;   test_limits(Limits, Timeout, Limits1),
        setup_call_cleanup(
            save_state(Saved),
            ( catch(apply_setup(Setup), E, true),
              (   nonvar(E)
              ->  error_text(E, Text),
                  Status = failed,
                  format(string(Message), "its set-up failed: ~w", [Text])
              ;   helpers_module(Helpers, Mod, run_checked(Test, Mod, Limits1, Status, Message))
              ) ),
            restore_state(Saved))
    ).

% Run Goal with Mod the module the test's goals run in: user, or, for a
% file with helper predicates, a temporary module that holds them and
% inherits from user (so the knowledge base's predicates are visible),
% gone after the test.
:- meta_predicate helpers_module(+, -, 0).
helpers_module([], user, Goal) :-
    !,
    call(Goal).
helpers_module(Helpers, Mod, Goal) :-
    in_temporary_module(Mod,
                        forall(member(C, Helpers), assertz(Mod:C)),
                        Goal).

test_limits(limits(S, I), Timeout, limits(S1, I)) :-
    (   Timeout == none -> S1 = S ; S1 = Timeout ).

run_checked(Test, Mod, Limits, Status, Message) :-
    Test = house_test(_, _, _, _, Spec, Goals, _, _, _),
    Spec = spec(Expect, _, ForAll, _, _),
    goals_conj(Goals, Body),
    expect_goals(Expect, ExpGoals),
    (   ForAll == none -> Gens = [] ; Gens = [ForAll] ),
    append([Gens, [Body], ExpGoals], ToCheck),
    (   catch(( forall(member(G, ToCheck), checked_read_only(Mod:G, Limits)), Safe = true ),
              E, ( Safe = false, unsafe_message(E, Message) ))
    ->  true
    ;   Safe = false, Message = "the test could not be checked"
    ),
    (   Safe == true
    ->  (   ForAll == none
        ->  run_case(Test, Mod, Limits, Status, Message)
        ;   run_forall(Test, Mod, ForAll, Limits, Status, Message)
        )
    ;   Status = failed
    ).

% The sandbox check under the test's own time limit (library(sandbox)
% may not end: limited_call:check_read_only/2; none: its default).
checked_read_only(Goal, limits(S, _)) :-
    (   number(S) -> check_read_only(Goal, S) ; check_read_only(Goal) ).

goals_conj([G], G) :- !.
goals_conj([G|Gs], (G, C)) :- goals_conj(Gs, C).

expect_goals(true(C), [C]).
expect_goals(fail, []).
expect_goals(throws(_), []).
expect_goals(all(T, Op, L), [G]) :- G =.. [Op, T, L].
expect_goals(set(T, Op, L), [G]) :- G =.. [Op, T, L].


% The cases of a forall/1 test: one run of the body each, every failure
% reported with the generator's bindings.
run_forall(Test, Mod, Gen, Limits, Status, Message) :-
    Test = house_test(_, _, _, _, _, _, Vars, _, _),
    named_vars_in(Gen, Vars, GenNamed),
    max_forall_cases(Max),
    Max1 is Max + 1,
    limited(findall(GenNamed, limit(Max1, Mod:Gen), Cases), Limits, Outcome),
    (   Outcome \== true
    ->  Status = failed,
        outcome_error_text(Outcome, Limits, Text),
        format(string(Message), "its forall/1 generator: ~w", [Text])
    ;   length(Cases, N),
        N > Max
    ->  Status = failed,
        format(string(Message), "its forall/1 generator has more than ~D solutions: narrow it", [Max])
    ;   Cases == []
    ->  Status = failed,
        Message = "its forall/1 generator has no solutions, so nothing was tested"
    ;   findall(Msg,
                ( member(Case, Cases),
                  copy_term(Test-GenNamed, Test1-GenNamed1),
                  GenNamed1 = Case,
                  run_case(Test1, Mod, Limits, failed, Msg0),
                  bindings_text(Case, CaseText),
                  format(string(Msg), "for ~w: ~w", [CaseText, Msg0]) ),
                Failures),
        length(Cases, NCases),
        (   Failures == []
        ->  Status = passed,
            format(string(Message), "~D cases", [NCases])
        ;   Status = failed,
            length(Failures, NF),
            Failures = [First|_],
            (   NF =:= 1
            ->  format(string(Message), "1 of ~D cases failed, ~w", [NCases, First])
            ;   format(string(Message), "~D of ~D cases failed, first ~w", [NF, NCases, First])
            )
        )
    ).

memberchk_eq(X, [Y|Ys]) :- ( X == Y -> true ; memberchk_eq(X, Ys) ).

% One run of the body, judged by the test's expectation.
run_case(Test, Mod, Limits, Status, Message) :-
    Test = house_test(_, _, _, _, spec(Expect, _, _, _, _), Goals, Vars,
                      source(_, GoalTexts, ExpectText), _),
    case(Expect, Mod, Goals, Vars, texts(GoalTexts, ExpectText), Limits, Status, Message).

case(true(Cmp), Mod, Goals, Vars, Texts, Limits, Status, Message) :-
    instrumented(Mod, Goals, Vars, IBody),
    names_in(Cmp, Vars, CmpNames),
    W = ( nb_setval(house_test_reached, r(0, [])),
          (   IBody
          ->  (   Mod:Cmp -> R = pass ; R = wrong )
          ;   nb_getval(house_test_reached, Reached),
              R = failed(Reached)
          ) ),
    limited(W, Limits, Outcome),
    (   Outcome \== true
    ->  Status = failed, outcome_error_text(Outcome, Limits, Message)
    ;   R == pass
    ->  Status = passed, Message = ""
    ;   R == wrong
    ->  Status = failed, wrong_message(CmpNames, Vars, Texts, Message)
    ;   R = failed(Reached)
    ->  Status = failed, failed_message(Reached, Goals, Vars, Texts, Limits, Message)
    ).
case(fail, Mod, Goals, Vars, _, Limits, Status, Message) :-
    goals_conj(Goals, Body),
    limited(( Mod:Body -> R = succeeded ; R = failed ), Limits, Outcome),
    (   Outcome \== true
    ->  Status = failed, outcome_error_text(Outcome, Limits, Message)
    ;   R == failed
    ->  Status = passed, Message = ""
    ;   Status = failed,
        bound_bindings(Vars, Bound),
        (   Bound == []
        ->  Message = "expected the goal to fail, but it succeeded"
        ;   bindings_text(Bound, BT),
            format(string(Message), "expected the goal to fail, but it succeeded with ~w", [BT])
        )
    ).
case(throws(Expected), Mod, Goals, _, _, Limits, Status, Message) :-
    goals_conj(Goals, Body),
    limited(catch(( Mod:Body -> R = succeeded ; R = failed ), Ex, R = threw(Ex)), Limits, Outcome),
    value_text(Expected, ET),
    (   Outcome \== true
    ->  Status = failed, outcome_error_text(Outcome, Limits, Message)
    ;   R = threw(Ex), \+ Ex \= Expected
    ->  Status = passed, Message = ""
    ;   R = threw(Ex)
    ->  Status = failed,
        value_text(Ex, XT),
        format(string(Message), "expected it to throw ~w, got ~w", [ET, XT])
    ;   Status = failed,
        format(string(Message), "expected it to throw ~w, but it ~w", [ET, R])
    ).
case(all(T, Op, L), Mod, Goals, _, texts(_, Text), Limits, Status, Message) :-
    goals_conj(Goals, Body),
    limited(findall(T, Mod:Body, Got), Limits, Outcome),
    solutions_result(Outcome, Limits, all(Text), Op, Got, L, Status, Message).
case(set(T, Op, L), Mod, Goals, _, texts(_, Text), Limits, Status, Message) :-
    goals_conj(Goals, Body),
    limited(findall(T, Mod:Body, Got0), Limits, Outcome),
    (   Outcome == true -> sort(Got0, Got) ; Got = [] ),
    (   is_list(L) -> sort(L, L1) ; L1 = L ),
    solutions_result(Outcome, Limits, set(Text), Op, Got, L1, Status, Message).

solutions_result(Outcome, Limits, _, _, _, _, failed, Message) :-
    Outcome \== true,
    !,
    outcome_error_text(Outcome, Limits, Message).
solutions_result(_, _, Kind, Op, Got, L, Status, Message) :-
    G =.. [Op, Got, L],
    (   catch(G, _, fail)
    ->  Status = passed, Message = ""
    ;   Status = failed,
        value_text(Got, GT),
        (   Kind = all(Text) -> What = "all solutions:" ; Kind = set(Text), What = "the set of solutions:" ),
        (   is_list(L), is_list(Got)
        ->  difference_text(Got, L, Diff)
        ;   Diff = ""
        ),
        format(string(Message), "expected ~w ~w, got ~w~w", [What, Text, GT, Diff])
    ).

difference_text(Got, Expected, Text) :-
    exclude([X]>>memberchk(X, Expected), Got, Extra),
    exclude([X]>>memberchk(X, Got), Expected, Missing),
    (   Missing == [] -> T1 = "" ; value_text(Missing, MT), format(string(T1), "; missing ~w", [MT]) ),
    (   Extra == [] -> T2 = "" ; value_text(Extra, XT), format(string(T2), "; not expected ~w", [XT]) ),
    string_concat(T1, T2, Text).

% The body with a mark after each top-level goal but the last: the
% furthest mark reached tells which goal failed, and the variables'
% values there.
instrumented(Mod, [G], _, Mod:G) :-
    !.
instrumented(Mod, Goals, Vars, IBody) :-
    length(Goals, N),
    numlist(1, N, Ks),
    maplist(mark_goal(Mod, Vars, N), Goals, Ks, Parts),
    goals_conj(Parts, IBody).

mark_goal(Mod, Vars, N, G, K, Part) :-
    (   K < N
    ->  Part = (Mod:G, house_tests:reached(K, Vars))
    ;   Part = Mod:G
    ).

%   reached(+K, +Vars): goal K of the body succeeded, with Vars. Kept in
%   a global variable of the thread running the test (the worker of
%   limited_call/2), which copies it.
:- public reached/2.
reached(K, Vars) :-
    nb_getval(house_test_reached, r(K0, _)),
    (   K > K0
    ->  nb_setval(house_test_reached, r(K, Vars))
    ;   true
    ).

% The names of the test's variables that occur in Term (before the run
% binds them).
names_in(Term, Vars, Names) :-
    named_vars_in(Term, Vars, Pairs),
    findall(N, member(N=_, Pairs), Names).

% The Name=Var pairs of Vars whose (unbound) variable occurs in Term,
% sharing the variables.
named_vars_in(Term, Vars, Pairs) :-
    term_variables(Term, TVs),
    include(var_in(TVs), Vars, Pairs).

var_in(Vs, _=V) :-
    var(V),
    memberchk_eq(V, Vs).

failed_message(r(K, Snapshot), Goals, Vars, texts(Texts, _), Limits, Message) :-
    length(Goals, N),
    K1 is K + 1,
    instantiated_goal(K1, Goals, Vars, Snapshot, Instance),
    route_hint(Instance, Limits, Hint),
    (   N =:= 1
    ->  format(string(Message), "the goal failed~w", [Hint])
    ;   nth1(K1, Goals, Failed),
        nth1(K1, Texts, Text0),
        ( Text0 == "" -> value_text_named(Failed, Vars, Text) ; Text = Text0 ),
        names_in(Failed, Vars, Names),
        bound_named(Snapshot, Names, Bound),
        (   Bound == []
        ->  format(string(Message), "goal ~w of ~w failed: ~w~w", [K1, N, Text, Hint])
        ;   bindings_text(Bound, BT),
            format(string(Message), "goal ~w of ~w failed: ~w, with ~w~w", [K1, N, Text, BT, Hint])
        )
    ).

% The pairs of Pairs whose name is one of Names and whose value is bound.
bound_named(Pairs, Names, Bound) :-
    findall(VN=V, ( member(VN=V, Pairs), memberchk(VN, Names), nonvar(V) ), Bound).

% Goal K as it was called: a copy of it with the values the variables had
% when goal K - 1 succeeded.
instantiated_goal(K, Goals, Vars, Snapshot, Instance) :-
    copy_term(Goals-Vars, Goals1-Vars1),
    forall(member(VN=V, Snapshot),
           ( memberchk(VN=V1, Vars1) -> ignore(V1 = V) ; true )),
    nth1(K, Goals1, Instance).

% Why a route/3,4 goal failed, as `hestia route` says it: ", no route from
% A to B: door door_four is closed" (or not connected at all).
route_hint(Goal, Limits, Hint) :-
    (   route_goal(Goal, From, To, Opts),
        atom(From), atom(To),
        limited(catch(( route_blockers(From, To, Doors, Opts) -> R = Doors ; R = unconnected ),
                      _, R = error),
                Limits, true),
        R \== error, R \== []
    ->  (   R == unconnected
        ->  format(string(Hint), " (~w and ~w are not connected, even with every door open)", [From, To])
        ;   atomic_list_concat(R, ', ', DT),
            (   R = [_] -> Word = "door", Verb = "is" ; Word = "doors", Verb = "are" ),
            format(string(Hint), " (no route from ~w to ~w: ~w ~w ~w closed)", [From, To, Word, DT, Verb])
        )
    ;   Hint = ""
    ).

route_goal(route(F, T, _), F, T, []).
route_goal(route(F, T, _, O), F, T, O) :- is_list(O).

wrong_message(CmpNames, Vars, texts(_, CmpText), Message) :-
    bound_named(Vars, CmpNames, Bound),
    (   Bound == []
    ->  format(string(Message), "expected ~w, but it is false", [CmpText])
    ;   bindings_text(Bound, BT),
        format(string(Message), "expected ~w, got ~w", [CmpText, BT])
    ).

bound_bindings(Vars, Bound) :-
    include([N=V]>>( nonvar(V), \+ sub_atom(N, 0, _, _, '_') ), Vars, Bound).

% limited(:Goal, +Limits, -Outcome): Goal under the limits, its bindings
% kept; Outcome true, false or error(E).
limited(Goal, limits(S, I), Outcome) :-
    catch(( limited_call(house_tests:Goal, limits(S, I, false)) -> Outcome = true ; Outcome = false ),
          E, Outcome = error(E)).

outcome_error_text(false, _, "the goal failed").
outcome_error_text(error(E), Limits, Text) :-
    limit_text(E, Limits, Text),
    !.
outcome_error_text(error(E), _, Text) :-
    error_text(E, T0),
    format(string(Text), "it raised an error: ~w", [T0]).

limit_text(time_limit_exceeded, limits(S, _), Text) :-
    format(string(Text), "stopped: it ran over its time limit of ~w s (a loop? give the test timeout(S) if it needs longer)", [S]).
limit_text(error(resource_error(inferences), _), limits(_, I), Text) :-
    format(string(Text), "stopped: it used more than ~D inferences (a loop?)", [I]).
limit_text(error(resource_error(R), _), _, Text) :-
    R \== inferences,
    format(string(Text), "stopped: it ran out of ~w (an endless recursion?)", [R]).


                 /*******************************
                 *        SET-UP AND STATE      *
                 *******************************/

% The robot-set state (robot_state.pl) and the test's clock, saved and
% cleared before a test, restored after it.
save_state(state(Robot, Times)) :-
    robot_state_snapshot(Robot),
    findall(T, test_time(T), Times),
    clear_state.

clear_state :-
    clear_robot_state,
    retractall(test_time(_)).

restore_state(state(Robot, Times)) :-
    clear_state,
    restore_robot_state(Robot),
    forall(member(T, Times), assertz(test_time(T))).

apply_setup(Actions) :-
    maplist(apply_action, Actions).

apply_action(time(S)) :-
    retractall(test_time(_)),
    assertz(test_time(S)).
apply_action(door(D, S)) :-
    now(T),
    set_door_state(D, S, test, T).
apply_action(hazard(Id, Kind, Room, Shape)) :-
    add_observed_hazard(Id, Kind, Room, Shape, 1.0).
apply_action(seen(P, R, T0)) :-
    ( T0 == test_time -> now(T) ; T = T0 ),
    see_person(P, R, T).


                 /*******************************
                 *        WHOLE FILES (CLI)     *
                 *******************************/

%!  house_test_results(+File, +Limits, -Result) is nondet.
%
%   Read File and, if it has no errors, run its tests one by one: the
%   solutions are first each diagnostic as diagnostic(File, Line, Col,
%   Severity, Code, Message), then, on backtracking, each test's
%   result/7 (run_house_test/3) as it is run. For callers that report
%   progress (`hestia test`).

house_test_results(File, Limits, Result) :-
    house_test_results(File, Limits, [], Result).

%!  house_test_results(+File, +Limits, +Only, -Result) is nondet.
%
%   As house_test_results/3, running only the tests Only selects: a list
%   of texts "Unit" (every test of the unit) or "Unit:Test", as plunit's
%   run_tests/1 takes them; [] selects every test.

house_test_results(File, Limits, Only, Result) :-
    must_be(list, Only),
    read_house_tests(File, Tests, Diags),
    (   member(Result, Diags)
    ;   \+ memberchk(diagnostic(_, _, _, error, _, _), Diags),
        member(Test, Tests),
        selected(Only, Test),
        run_house_test(Test, Limits, Result)
    ).

selected([], _) :- !.
selected(Only, house_test(_, _, Unit, Name, _, _, _, _, _)) :-
    format(string(U), "~w", [Unit]),
    format(string(UN), "~w:~w", [Unit, Name]),
    member(Spec0, Only),
    text_to_string(Spec0, Spec),
    ( Spec == U ; Spec == UN ),
    !.
