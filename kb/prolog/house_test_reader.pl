:- module(house_test_reader,
          [ read_house_tests/3,         % +File, -Tests, -Diagnostics
            house_test_option/2         % ?Option, ?Doc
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
:- use_module(limited_call).
:- use_module(house_test_messages).

/** <module> Reading house test files: terms to test descriptions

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
line and column. Each test becomes a house_test/9 term with its
position, options and goals, which house_tests.pl runs. A helper
clause whose body could change anything (limited_call:read_only_goal/1)
is refused here, before anything runs; test bodies are checked when
they run.
*/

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
    (   nth1(K, Goals, G), var(G)
    ->  nth1(K, GoalPoss, GPos),
        (   member(VName=V, Vars), V == G -> true ; VName = '_' ),
        format(string(M3), "~w is a variable where a goal should be: write the goal itself", [VName]),
        bad(not_a_goal, GPos, M3)
    ;   true
    ),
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

% The top-level conjuncts of a body with their layouts. A variable
% conjunct is one goal: unifying it with (A, B) recursed until the
% stacks ran out (1 GB, 9 s: fuzz finding 17).
conjuncts(Body, Pos, Goals, Poss) :-
    (   nonvar(Body),
        Body = (A, B)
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
