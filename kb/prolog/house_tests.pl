:- module(house_tests,
          [ read_house_tests/3,         % +File, -Tests, -Diagnostics
            run_house_test/3,           % +Test, +Limits, -Result
            house_test_results/3,       % +File, +Limits, -Result
            house_test_results/4,       % +File, +Limits, +Only, -Result
            house_test_option/2,        % ?Option, ?Doc
            now/1,                      % -Time
            unknown_predicate_text/2,   % +PI, -Text
            visible_predicate/1         % ?Name/Arity
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(occurs)).
:- use_module(library(date)).
:- use_module(source_text).
:- use_module(topology).
:- use_module(doors).
:- use_module(hazards).
:- use_module(people).
:- use_module(objects).
:- use_module(host).
:- use_module(library(sandbox), []).

/** <module> Rule unit tests for a house, written by the people who set it up

A house test file (`*.plt` beside a house's facts) holds plunit-style
tests of what the house's facts mean:

```
:- begin_tests(reachability).

test(every_room_from_the_kitchen, forall(room(R))) :-
    route(kitchen, R, _).

test(bathroom_cost, true(Cost =< 500)) :-
    route(kitchen, bathroom, route(_, _, _, Cost)).

test(no_way_with_door_four_closed, [door(door_four, closed), fail]) :-
    route(kitchen, bedroom, _).

:- end_tests(reachability).
```

It is read as data, never consulted: the only directives are
`:- begin_tests(Unit)`, `:- begin_tests(Unit, Options)` and
`:- end_tests(Unit)`, the only clauses `test(Name)` and `test(Name,
Options)`, each with a body or none. Anything else is an error at its
line and column. Test bodies and the goals in options are the one place
where caretaker-written code runs, and they run as console goals do:
read-only (host:check_read_only/1: no files, shell, halt, or changes),
in a thread of their own under a time and an inference limit
(host:limited_call/2), so a test that loops or catches everything is
stopped, reported as failed, and the run goes on.

Every test starts from the facts alone: no door state set by the robot,
no observed hazard, no sighting, no mapped object. Its options may set some for its own run
(house_test_option/2 lists them); the state before the test is restored
after it. Nothing here touches the state store.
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

%!  house_test_option(?Option, ?Doc) is nondet.
%
%   The options of test/2 and begin_tests/2 in a house test file, with
%   what they do. Expectations (at most one per test; default `true`):
%   `true`, `true(Cmp)` or just `Cmp` (a comparison such as `Cost =<
%   800`), `fail`, `throws(E)`, `error(E)`, `all(T Cmp List)`,
%   `set(T Cmp List)`. The others set up the test's run.

house_test_option(true(cmp), "the body succeeds and then Cmp holds, e.g. true(Cost =< 800); `Cost =< 800` alone means the same").
house_test_option(fail, "the body fails (has no solution)").
house_test_option(throws(error), "the body throws an exception that unifies with Error").
house_test_option(error(formal), "the body throws error(Formal, _), e.g. error(existence_error(node, _))").
house_test_option(all(template_cmp_list), "the solutions of Template over the body, in order, compare with List, e.g. all(R == [a, b])").
house_test_option(set(template_cmp_list), "as all/1, sorted and without duplicates").
house_test_option(forall(generator), "run the test once for each solution of Generator, e.g. forall(room(R))").
house_test_option(door(door, state), "for this test the door is open, closed or unknown, e.g. door(door_one, closed)").
house_test_option(hazard(id, kind, room, shape), "for this test the robot has observed this hazard, e.g. hazard(bag, obstacle, corridor, circle(4.0, 0.2, 0.3))").
house_test_option(seen(person, room), "for this test the person was last seen in the room (at the test's time)").
house_test_option(seen(person, room, time), "as seen/2, at Time").
house_test_option(time(time), "the test runs at this time (UTC): \"2026-12-14T09:00\", date(2026,12,14)-(9:00) or seconds since the epoch; now/1 gives it").
house_test_option(setup(actions), "door/2, hazard/4, seen/2,3 and time/1 as one goal or a list: setup([door(door_one, closed), time(\"2026-12-14T09:00\")])").
house_test_option(timeout(seconds), "the test's time limit, instead of the run's (at most 60 s)").
house_test_option(nondet, "accepted for plunit compatibility: house tests never warn about choice points").
house_test_option(blocked(reason), "do not run the test; report it as blocked with Reason").

max_timeout(60).
max_forall_cases(1000).

                 /*******************************
                 *            READING           *
                 *******************************/

%!  read_house_tests(+File, -Tests, -Diagnostics) is det.
%
%   Read and check the house test file File without running anything.
%   Tests are house_test/9 terms in file order, for run_house_test/3;
%   Diagnostics are diagnostic(File, Line, Col, Severity, Code,
%   Message), in file order. Names in set-up options (doors, rooms,
%   people) are checked against the loaded house. Tests is meaningful
%   only if no diagnostic is an error.

read_house_tests(File, Tests, Diagnostics) :-
    setup_call_cleanup(
        nb_setval(house_tests_reading, state(none, [])),
        ( read_source(File, test_clause,
                      [document(file), noun(clause),
                       too_large("split the tests into several files")],
                      Values, Diags0),
          nb_getval(house_tests_reading, state(Open, _)),
          unclosed_unit(Open, File, Diags1)
        ),
        nb_setval(house_tests_reading, [])),
    (   \+ memberchk(house_test(_, _, _, _, _, _, _, _, _), Values),
        \+ memberchk(diagnostic(_, _, _, error, _, _), Diags0)
    ->  Diags3 = [diagnostic(File, 1, 1, warning, no_tests,
                             "this file has no tests: write them between :- begin_tests(Unit). and :- end_tests(Unit).")]
    ;   Diags3 = []
    ),
    append([Diags0, Diags1, Diags3], Diags2),
    sort_diagnostics(Diags2, Diagnostics),
    findall(C, member(helper(C), Values), Helpers),
    findall(T, ( member(T0, Values),
                 T0 = house_test(F, L, U, N, S, G, V, Src, _),
                 T = house_test(F, L, U, N, S, G, V, Src, Helpers) ),
            Tests).

unclosed_unit(none, _, []).
unclosed_unit(unit(Name, _, Line, Col), File,
              [diagnostic(File, Line, Col, error, unclosed_unit, M)]) :-
    format(string(M), "unit ~q is not closed: add :- end_tests(~q). after its last test", [Name, Name]).

% The reading state: the unit open (none or unit(Name, Options, Line,
% Col)) and the tests seen in it.
reading(Open, Seen) :-
    nb_getval(house_tests_reading, state(Open, Seen)).
set_reading(Open, Seen) :-
    nb_setval(house_tests_reading, state(Open, Seen)).

test_clause(Term, Vars, Pos, Loc, Result) :-
    loc_line_col(Loc, Line, Col),
    Loc = loc(File, _, _),
    reading(Open, Seen),
    (   catch(clause_result(Term, Vars, Pos, Loc, Open, Seen, Result0), E,
              ( E = bad(Code, SubPos, Msg)
              ->  subterm_line_col(Loc, SubPos, L, C),
                  Result0 = error(diagnostic(File, L, C, error, Code, Msg))
              ;   error_text(E, Text),
                  format(string(Msg), "this clause could not be checked: ~w", [Text]),
                  Result0 = error(diagnostic(File, Line, Col, error, internal, Msg))
              ))
    ->  Result = Result0
    ;   Result = error(diagnostic(File, Line, Col, error, internal,
                                  "this clause could not be checked"))
    ).

clause_result((:- Directive), _, Pos, Loc, Open, Seen, Result) :-
    !,
    directive_pos(Pos, DPos),
    directive(Directive, DPos, Loc, Open, Seen, Result).
clause_result((?- _), _, Pos, _, _, _, _) :-
    !,
    bad(directive, Pos, "queries are not allowed in a house test file: write the goal as the body of a test").
clause_result((Head :- Body), Vars, Pos, Loc, Open, Seen, Result) :-
    !,
    (   Pos = term_position(_, _, _, _, [HPos, BPos]) -> true ; HPos = Pos, BPos = Pos ),
    test_head(Head, Vars, (Head :- Body), HPos, Loc, Open, Seen, Body, BPos, Result).
clause_result((_ --> _), _, Pos, _, _, _, _) :-
    !,
    bad(not_a_test, Pos, "grammar rules are not allowed in a house test file").
clause_result(Head, Vars, Pos, Loc, Open, Seen, Result) :-
    test_head(Head, Vars, Head, Pos, Loc, Open, Seen, true, none, Result).

directive_pos(term_position(_, _, _, _, [DPos]), DPos) :- !.
directive_pos(Pos, Pos).

directive(begin_tests(Name), Pos, Loc, Open, Seen, Result) :-
    !,
    directive(begin_tests(Name, []), Pos, Loc, Open, Seen, Result).
directive(begin_tests(Name, Options), Pos, Loc, Open, _, ok) :-
    !,
    arg_pos(Pos, 1, NPos),
    (   atom(Name), Name \== []
    ->  true
    ;   bad(unit_name, NPos, "a unit name is a lower-case name such as routing: :- begin_tests(routing).")
    ),
    (   Open = unit(Other, _, OL, _)
    ->  format(string(M), "unit ~q (line ~w) is still open: add :- end_tests(~q). before this line",
               [Other, OL, Other]),
        bad(nested_unit, Pos, M)
    ;   true
    ),
    arg_pos(Pos, 2, OPos),
    loc_line_col(Loc, Line, Col),
    % the unit is open even if an option is wrong, so that its tests are
    % not also reported as outside a unit
    catch(unit_options(Options, OPos, Loc, UnitSpec), Bad,
          ( set_reading(unit(Name, unit([], none, none), Line, Col), []),
            throw(Bad) )),
    set_reading(unit(Name, UnitSpec, Line, Col), []).
directive(end_tests(Name), Pos, _, Open, _, ok) :-
    !,
    (   Open = unit(Name0, _, _, _)
    ->  (   Name == Name0
        ->  set_reading(none, [])
        ;   format(string(M), "this ends unit ~q, but the open unit is ~q: write :- end_tests(~q).",
                   [Name, Name0, Name0]),
            bad(unit_mismatch, Pos, M)
        )
    ;   format(string(M), "no unit is open: add :- begin_tests(~q). before its tests", [Name]),
        bad(unit_mismatch, Pos, M)
    ).
directive(Directive, _, Loc, _, _, warning(diagnostic(File, Line, Col, warning, declaration, M))) :-
    harmless_directive(Directive),
    !,
    Loc = loc(File, _, _),
    loc_line_col(Loc, Line, Col),
    M = "this directive is not needed in a house test file (plunit and the knowledge base are loaded already) and is ignored".
directive(_, _, _, _, _, _) :-
    bad(directive, none,
        "only :- begin_tests(Unit). and :- end_tests(Unit). may appear as directives in a house test file; \c
         nothing else in it is run: remove this line").

% What plunit files copied from elsewhere often start with: loading plunit
% or a standard library, which house tests have already.
harmless_directive(use_module(library(L))) :-
    atom(L),
    memberchk(L, [plunit, lists, apply, aggregate, pairs, yall, error, option, ordsets, debug]).
harmless_directive(use_module(library(L), _)) :-
    harmless_directive(use_module(library(L))).

test_head(Head, Vars, Clause, HPos, Loc, _, _, Body, BPos, Result) :-
    \+ Head = test(_),
    \+ Head = test(_, _),
    !,
    helper_clause(Head, Body, Vars, Clause, HPos, BPos, Loc, Result).
test_head(Head, Vars, Clause, HPos, Loc, Open, Seen, Body, BPos, Result) :-
    (   Head = test(Name) -> Options = [], OPos = none
    ;   Head = test(Name, Options), arg_pos(HPos, 2, OPos)
    ),
    (   Open = unit(Unit, UnitSpec, _, _)
    ->  true
    ;   bad(no_unit, HPos, "this test is outside a unit: put it between :- begin_tests(Unit). and :- end_tests(Unit).")
    ),
    arg_pos(HPos, 1, NPos),
    (   atom(Name), Name \== []
    ->  true
    ;   bad(test_name, NPos, "a test name is a lower-case name such as kitchen_reaches_bedroom")
    ),
    (   memberchk(Name, Seen)
    ->  format(string(M2), "test ~q is already in unit ~q: give each test its own name", [Name, Unit]),
        bad(duplicate_test, NPos, M2)
    ;   true
    ),
    (   callable(Body)
    ->  true
    ;   bad(not_a_goal, BPos, "the body of a test must be a goal, such as route(kitchen, bedroom, _)")
    ),
    test_options(Options, OPos, Loc, UnitSpec, Spec, ExpectText),
    set_reading(Open, [Name|Seen]),
    Loc = loc(File, _, _),
    loc_line_col(Loc, Line, _),
    conjuncts(Body, BPos, Goals, GoalPoss),
    maplist(subterm_text(Loc), GoalPoss, GoalTexts),
    (   BPos == none -> BodyText = "true" ; subterm_text(Loc, BPos, BodyText) ),
    Test = house_test(File, Line, Unit, Name, Spec, Goals, Vars,
                      source(BodyText, GoalTexts, ExpectText), []),
    format(string(What), "test ~q", [Name]),
    singleton_warnings(Vars, Clause, What, Loc, Warnings),
    Result = ok(Test, Warnings).

% A clause that is not a test defines a helper predicate for the file's
% tests. Its body must be read-only like a test's (checked here for
% database changes, and by library(sandbox) with the test that calls it),
% and it may not hide a predicate of the knowledge base or of Prolog.
helper_clause(Head, Body, Vars, Clause, HPos, BPos, Loc, ok(helper(Clause), Warnings)) :-
    (   callable(Head), \+ Head = (_:_)
    ->  true
    ;   format(string(M0), "~q is neither a test nor a helper predicate's head", [Head]),
        bad(not_a_test, HPos, M0)
    ),
    functor(Head, N, A),
    (   hidden_predicate(N/A, Whose)
    ->  format(string(M1), "a helper ~w/~w would hide ~w ~w/~w: give it another name", [N, A, Whose, N, A]),
        bad(helper_name, HPos, M1)
    ;   true
    ),
    (   callable(Body)
    ->  true
    ;   bad(not_a_goal, BPos, "the body of a helper must be a goal")
    ),
    catch(read_only_goal(Body), E,
          ( unsafe_message(E, M2), bad(not_allowed, BPos, M2) )),
    format(string(What), "helper ~w/~w", [N, A]),
    singleton_warnings(Vars, Clause, What, Loc, Warnings).

hidden_predicate(N/A, "Prolog's") :-
    functor(H, N, A),
    (   predicate_property(system:H, defined)
    ;   memberchk(N/A, [(',')/2, (;)/2, (->)/2, (*->)/2, (\+)/1, call/_, (:-)/_, (?-)/1])
    ),
    !.
hidden_predicate(N/A, "the knowledge base's") :-
    visible_predicate(N/A),
    !.

% A named variable that occurs once in a test is most often a typo
% (route(kitchen, bedroom, R), length(Route, N)): a warning, as the
% compiler would give.
singleton_warnings(Vars, Clause, What, Loc, Warnings) :-
    Loc = loc(File, _, _),
    loc_line_col(Loc, Line, Col),
    findall(diagnostic(File, Line, Col, warning, singleton, M),
            ( member(VName=V, Vars),
              \+ sub_atom(VName, 0, _, _, '_'),
              occurrences_of_var(V, Clause, 1),
              format(string(M), "variable ~w appears only once in ~w: a typo? \c
                                 (write _~w if it is meant)", [VName, What, VName]) ),
            Warnings).

% The top-level conjuncts of a body with their layouts.
conjuncts(Body, Pos, Goals, Poss) :-
    (   Body = (A, B)
    ->  (   nonvar(Pos), Pos = term_position(_, _, _, _, [PA, PB]) -> true ; PA = none, PB = none ),
        conjuncts(A, PA, GA, PsA),
        conjuncts(B, PB, GB, PsB),
        append(GA, GB, Goals),
        append(PsA, PsB, Poss)
    ;   Goals = [Body], Poss = [Pos]
    ).

arg_pos(Pos, N, APos) :-
    (   nonvar(Pos), Pos = term_position(_, _, _, _, Args), nth1(N, Args, APos0)
    ->  APos = APos0
    ;   APos = Pos
    ).

bad(Code, Pos, Message) :-
    throw(bad(Code, Pos, Message)).

%   spec(Expect, Setup, ForAll, Timeout, Blocked)
%   Expect: true(Cmp) | fail | throws(E) | all(T, Op, L) | set(T, Op, L)
%   Setup: list of door(D, S), hazard(I, K, R, Sh), seen(P, R, T), time(S)
%   ForAll: none | Generator
%   Timeout: none | Seconds
%   Blocked: none | Reason

unit_options(Options, Pos, Loc, unit(Setup, Timeout, Blocked)) :-
    option_list(Options, Pos, Items),
    foldl(unit_option(Loc), Items, unit([], none, none), unit(Setup0, Timeout, Blocked)),
    reverse(Setup0, Setup).

unit_option(_, O-P, unit(S0, T0, B0), unit(S, T, B)) :-
    (   setup_option(O, P, Actions)
    ->  reverse(Actions, RA), append(RA, S0, S), T = T0, B = B0
    ;   O = timeout(Secs)
    ->  check_timeout(Secs, P), S = S0, T = Secs, B = B0
    ;   O = blocked(Why)
    ->  S = S0, T = T0, B = Why
    ;   format(string(M), "~q is not a unit option: a unit may set door/2, hazard/4, seen/2,3, time/1, \c
                           setup/1, timeout/1 and blocked/1 for all its tests", [O]),
        bad(unit_option, P, M)
    ).

test_options(Options, Pos, Loc, unit(USetup, UTimeout, UBlocked), Spec, ExpectText) :-
    option_list(Options, Pos, Items),
    foldl(test_option(Loc), Items, s(none, [], none, none, none), s(Expect0, Setup0, ForAll, Timeout0, Blocked0)),
    (   Expect0 == none
    ->  Expect = true(true), ExpectText = "true"
    ;   Expect0 = e(Expect, _, ExpectText)
    ),
    reverse(Setup0, TSetup),
    append(USetup, TSetup, Setup1),
    check_setup(Setup1, Setup),
    ( Timeout0 == none -> Timeout = UTimeout ; Timeout = Timeout0 ),
    ( Blocked0 == none -> Blocked = UBlocked ; Blocked = Blocked0 ),
    Spec = spec(Expect, Setup, ForAll, Timeout, Blocked).

option_list(Options, Pos, Items) :-
    (   is_list(Options)
    ->  (   nonvar(Pos), Pos = list_position(_, _, EPs, _)
        ->  pairs_keys_values(Items, Options, EPs)
        ;   findall(O-Pos, member(O, Options), Items)
        )
    ;   var(Options)
    ->  bad(option, Pos, "test options must be given, not a variable: write test(Name, [fail]) or test(Name)")
    ;   Items = [Options-Pos]
    ),
    (   member(O-P, Items), var(O)
    ->  bad(option, P, "an option may not be a variable")
    ;   true
    ).

test_option(Loc, O-P, s(E0, S0, F0, T0, B0), s(E, S, F, T, B)) :-
    (   expectation(O, Exp)
    ->  (   E0 = e(_, P0, _)
        ->  subterm_line_col(Loc, P0, L0, C0),
            format(string(M), "a test has one expectation, and ~w:~w already gives one: keep one of them", [L0, C0]),
            bad(option, P, M)
        ;   expectation_text(O, P, Loc, Text),
            E = e(Exp, P, Text)
        ),
        S = S0, F = F0, T = T0, B = B0
    ;   setup_option(O, P, Actions)
    ->  reverse(Actions, RA), append(RA, S0, S), E = E0, F = F0, T = T0, B = B0
    ;   O = forall(Gen)
    ->  (   callable(Gen) -> true ; bad(option, P, "forall/1 takes a goal, e.g. forall(room(R))") ),
        (   F0 == none -> true ; bad(option, P, "a test has at most one forall/1") ),
        F = Gen, E = E0, S = S0, T = T0, B = B0
    ;   O = timeout(Secs)
    ->  check_timeout(Secs, P), T = Secs, E = E0, S = S0, F = F0, B = B0
    ;   O == nondet
    ->  E = E0, S = S0, F = F0, T = T0, B = B0
    ;   O = blocked(Why)
    ->  B = Why, E = E0, S = S0, F = F0, T = T0
    ;   unsupported_option(O, Why)
    ->  format(string(M), "~w is not supported in house tests: ~w", [O, Why]),
        bad(option, P, M)
    ;   format(string(M), "~q is not a test option; the options are true(Cmp) or a comparison such as \c
                           Cost =< 800, fail, throws(E), error(E), all(T == List), set(T == List), forall(G), \c
                           door(D, State), hazard(Id, Kind, Room, Shape), seen(Person, Room), time(T), \c
                           setup(Actions), timeout(S), nondet and blocked(Why)", [O]),
        bad(option, P, M)
    ).

expectation(true, true(true)).
expectation(true(C), true(C)) :- callable(C).
expectation(fail, fail).
expectation(false, fail).
expectation(throws(E), throws(E)).
expectation(error(E), throws(error(E, _))).
expectation(all(Spec), all(T, Op, L)) :- nonvar(Spec), Spec =.. [Op, T, L], cmp_op(Op).
expectation(set(Spec), set(T, Op, L)) :- nonvar(Spec), Spec =.. [Op, T, L], cmp_op(Op).
expectation(C, true(C)) :- compound(C), C =.. [Op, _, _], cmp_op(Op).

% What a failure report shows as expected: the comparison as written.
expectation_text(O, P, Loc, Text) :-
    (   O =.. [F, _], memberchk(F, [true, all, set])
    ->  arg_pos(P, 1, AP)
    ;   AP = P
    ),
    subterm_text(Loc, AP, Text0),
    (   Text0 == "" -> term_string(O, Text) ; Text = Text0 ).

cmp_op(==). cmp_op(=). cmp_op(=@=). cmp_op(\==). cmp_op(\=). cmp_op(\=@=).
cmp_op(=:=). cmp_op(=\=). cmp_op(<). cmp_op(>). cmp_op(=<). cmp_op(>=).

unsupported_option(setup(G), Why) :-
    \+ actions(G, _),
    Why = "setup/1 here only sets doors, hazards, sightings and the time (door/2, hazard/4, seen/2,3, time/1)".
unsupported_option(cleanup(_), "nothing to clean up: every test starts from the facts alone").
unsupported_option(condition(_), "use blocked(Why) to skip a test").
unsupported_option(fixme(_), "use blocked(Why) to skip a test").
unsupported_option(occurs_check(_), "house tests run with the default unification").

check_timeout(Secs, P) :-
    max_timeout(Max),
    (   number(Secs), Secs > 0, Secs =< Max
    ->  true
    ;   format(string(M), "timeout/1 takes a number of seconds greater than 0 and at most ~w", [Max]),
        bad(option, P, M)
    ).

% setup_option(+Option, +Pos, -Actions): Option sets up the test's run.
setup_option(setup(G), P, Actions) :-
    !,
    actions(G, Actions0),
    maplist(check_action(P), Actions0, Actions).
setup_option(O, P, [A]) :-
    action_term(O),
    check_action(P, O, A).

actions(G, _) :- var(G), !, fail.
actions([], []) :- !.
actions([A|As], L) :- !, actions(A, L1), actions(As, L2), append(L1, L2, L).
actions((A, B), L) :- !, actions(A, L1), actions(B, L2), append(L1, L2, L).
actions(A, [A]) :- action_term(A).

action_term(door(_, _)).
action_term(hazard(_, _, _, _)).
action_term(seen(_, _)).
action_term(seen(_, _, _)).
action_term(time(_)).

% Actions are checked now, against the loaded house, so that a typo in a
% door's name is an error at its line, with suggestions.
check_action(P, A, Checked) :-
    (   ground(A)
    ->  true
    ;   bad(setup, P, "set-up options may not hold variables: name the door, room or person")
    ),
    catch(checked_action(A, Checked), E,
          ( error_text(E, Text),
            value_text(A, AT),
            format(string(M), "~w: ~w", [AT, Text]),
            bad(setup, P, M) )).

checked_action(door(D, S), door(D, S)) :-
    check_door_state(D, S).
checked_action(hazard(Id, Kind, Room, Shape), hazard(Id, Kind, Room, Shape)) :-
    check_observed_hazard(Id, Kind, Room, Shape, 1.0).
checked_action(seen(P, R), seen(P, R, test_time)) :-
    check_sighting(P, R, 0).
checked_action(seen(P, R, T), seen(P, R, S)) :-
    time_stamp(T, S),
    check_sighting(P, R, S).
checked_action(time(T), time(S)) :-
    time_stamp(T, S).

time_stamp(T, S) :-
    (   number(T)
    ->  S = T
    ;   T = date(Y, M, D)-(H:Min), integer(Y), integer(M), integer(D), integer(H), integer(Min)
    ->  date_time_stamp(date(Y, M, D, H, Min, 0, 0, -, -), S)
    ;   (   string(T) ; atom(T) ),
        catch(parse_time(T, iso_8601, S), _, fail)
    ->  true
    ;   domain_error(time, T)
    ).

check_setup(Actions, Checked) :-
    % time first, so that seen/2 and door states carry the test's time
    partition([A]>>(A = time(_)), Actions, Times, Others),
    append(Times, Others, Checked).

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
%   The robot-set state (door states, observed hazards, sightings) is
%   cleared for the test, set by its options, and restored after it.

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
    (   catch(( forall(member(G, ToCheck), check_read_only(Mod:G)), Safe = true ),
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

goals_conj([G], G) :- !.
goals_conj([G|Gs], (G, C)) :- goals_conj(Gs, C).

expect_goals(true(C), [C]).
expect_goals(fail, []).
expect_goals(throws(_), []).
expect_goals(all(T, Op, L), [G]) :- G =.. [Op, T, L].
expect_goals(set(T, Op, L), [G]) :- G =.. [Op, T, L].

unsafe_message(E, Message) :-
    (   E = error(permission_error(call, sandboxed, G), _)
    ->  goal_pi_text(G, PI),
        format(string(Why), "~w may have side effects", [PI])
    ;   E = error(permission_error(modify, database, G), _)
    ->  goal_pi_text(G, PI),
        format(string(Why), "~w changes the knowledge base", [PI])
    ;   E = error(existence_error(procedure, PI0), _)
    ->  unknown_predicate_text(PI0, Why)
    ;   error_text(E, Why)
    ),
    (   E = error(existence_error(procedure, _), _)
    ->  format(string(Message), "~w", [Why])
    ;   format(string(Message), "not allowed: ~w; house tests may only read the knowledge base \c
                                 (no files, shell, halt or changes: set doors, hazards, sightings \c
                                 and the time with the test's options)", [Why])
    ).

goal_pi_text(G, Text) :-
    strip_module(G, _, P),
    (   callable(P) -> functor(P, N, A), format(string(Text), "~w/~w", [N, A])
    ;   format(string(Text), "~q", [P])
    ).

%!  unknown_predicate_text(+PI, -Text) is det.
%
%   Text says that the predicate PI (Name/Arity, possibly module
%   qualified, or a goal) is unknown and suggests the closest visible
%   predicates by name ("unknown predicate rout/3; did you mean
%   route/3?"), or the same name with another arity. Shared by the house
%   tests and the console.

unknown_predicate_text(PI0, Text) :-
    strip_module(PI0, _, PI1),
    (   PI1 = _/_ -> PI = PI1
    ;   callable(PI1) -> functor(PI1, N1, A1), PI = N1/A1
    ;   PI = PI1
    ),
    (   PI = Name/Arity, atom(Name)
    ->  findall(K, ( visible_predicate(K/_), K \== Name ), Ks0),
        sort(Ks0, Ks),
        topology:closest_names(Name, Ks, 3, Close),
        findall(C/CA, ( member(C, Close),
                        findall(A1, visible_predicate(C/A1), As0),
                        sort(As0, As),
                        member(CA, As) ),
                Cands0),
        (   visible_predicate(Name/Other), Other \== Arity
        ->  format(string(Text), "unknown predicate ~w/~w, but ~w/~w exists: check the number of arguments",
                   [Name, Arity, Name, Other])
        ;   Cands0 = [_|_]
        ->  maplist([P, S]>>format(string(S), "~w", [P]), Cands0, CandTexts),
            atomic_list_concat(CandTexts, ', ', CT),
            format(string(Text), "unknown predicate ~w/~w; did you mean ~w?", [Name, Arity, CT])
        ;   format(string(Text), "unknown predicate ~w/~w: docs/house-tests.md lists the \c
                                  knowledge base's predicates", [Name, Arity])
        )
    ;   format(string(Text), "unknown predicate ~q", [PI])
    ).

%!  visible_predicate(?PI) is nondet.
%
%   PI is Name/Arity of a predicate that a test body or a console goal
%   can call by name: the knowledge base's exports (they are imported
%   into user) and user's own, without system ($) names.

visible_predicate(Name/Arity) :-
    current_predicate(user:Name/Arity),
    \+ sub_atom(Name, 0, _, _, $).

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

% Errors as the CLI words them ("unknown node 'bathrom'; did you mean
% bathroom?"), else as SWI-Prolog prints them.
error_text(error(existence_error(Kind, Name), context(_, Msg)), Text) :-
    string(Msg), memberchk(Kind, [node, door, person, task, hazard]),
    !,
    format(string(Text), "unknown ~w '~w'; ~w", [Kind, Name, Msg]).
error_text(error(existence_error(Kind, Name), _), Text) :-
    memberchk(Kind, [node, door, person, task, hazard]),
    !,
    format(string(Text), "unknown ~w '~w'", [Kind, Name]).
error_text(error(domain_error(time, T), _), Text) :-
    !,
    format(string(Text), "~q is not a time: write \"2026-12-14T09:00\" (UTC), date(2026,12,14)-(9:00) \c
                          or seconds since the epoch", [T]).
error_text(error(domain_error(door_state, S), _), Text) :-
    !,
    format(string(Text), "~q is not a door state: write open, closed or unknown", [S]).
error_text(error(domain_error(hazard_shape, S), _), Text) :-
    !,
    format(string(Text), "~q is not a hazard shape: write circle(X, Y, Radius) or \c
                          polygon([point(X, Y), ...]), in metres", [S]).
error_text(E, Text) :-
    E \= error(_, _),
    !,
    value_text(E, ET),
    format(string(Text), "~w (thrown, not an error(Formal, Context) term)", [ET]).
error_text(E, Text) :-
    message_text(E, T0),
    split_string(T0, "", "\n ", [Text]).

                 /*******************************
                 *        SET-UP AND STATE      *
                 *******************************/

save_state(state(Doors, Since, Hazards, Seen, Times, Objects)) :-
    findall(object(I, L, R, B), objects:object(I, L, R, B), Objects),
    findall(D-S, doors:state(D, S), Doors),
    findall(s(D, Src, T), doors:state_since(D, Src, T), Since),
    findall(h(I, K, R, Sh, C), observed_hazard(I, K, R, Sh, C), Hazards),
    findall(p(P, R, T), person_seen(P, R, T), Seen),
    findall(T, test_time(T), Times),
    clear_state.

clear_state :-
    retractall(doors:state(_, _)),
    retractall(doors:state_since(_, _, _)),
    retractall(hazards:observed_hazard(_, _, _, _, _)),
    retractall(people:person_seen(_, _, _)),
    retractall(objects:object(_, _, _, _)),
    retractall(test_time(_)).

restore_state(state(Doors, Since, Hazards, Seen, Times, Objects)) :-
    clear_state,
    forall(member(O, Objects), assertz(objects:O)),
    forall(member(D-S, Doors), assertz(doors:state(D, S))),
    forall(member(s(D, Src, T), Since), assertz(doors:state_since(D, Src, T))),
    forall(member(h(I, K, R, Sh, C), Hazards), assertz(hazards:observed_hazard(I, K, R, Sh, C))),
    forall(member(p(P, R, T), Seen), assertz(people:person_seen(P, R, T))),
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
                 *           PRINTING           *
                 *******************************/

value_text(V, Text) :-
    copy_term(V, C),
    numbervars(C, 0, _, [singletons(true)]),
    format(string(Text0), "~W", [C, [quoted(true), numbervars(true), max_depth(25),
                                     spacing(next_argument), portray(true)]]),
    shortened(Text0, Text).

% A report line stays readable: a value of thousands of characters (a
% generated atom) is cut, saying how long it was.
shortened(Text0, Text) :-
    max_value_chars(Max),
    string_length(Text0, Len),
    (   Len =< Max
    ->  Text = Text0
    ;   sub_string(Text0, 0, Max, _, Head),
        format(string(Text), "~w... (~D characters)", [Head, Len])
    ).

max_value_chars(200).

% Term printed with the test's variable names.
value_text_named(T, Vars, Text) :-
    format(string(Text), "~W", [T, [quoted(true), variable_names(Vars), max_depth(25),
                                    spacing(next_argument)]]).

bindings_text(Pairs, Text) :-
    maplist([N=V, S]>>( value_text(V, VT), format(string(S), "~w = ~w", [N, VT]) ), Pairs, Parts),
    atomic_list_concat(Parts, ', ', A),
    atom_string(A, Text).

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
