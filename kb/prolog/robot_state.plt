:- use_module(hestia_tests(testing)).

:- begin_tests(robot_state, [setup(thesis_house), cleanup(clear_robot_state)]).

% A dynamic predicate of a listed module that its snapshot misses would
% survive a clear or be lost by a restore: each gets a marker clause,
% which clear_robot_state/0 must remove and restore_robot_state/1 bring
% back.
test(every_dynamic_predicate_covered, Missed == []) :-
    clear_robot_state,
    findall(M:H, stateful_dynamic(M, H), Heads),
    assertion(Heads \== []),
    forall(member(M:H, Heads), assertz(M:H)),
    robot_state_snapshot(S),
    clear_robot_state,
    findall(M:H, ( member(M:H, Heads), \+ \+ clause(M:H, true) ), Kept),
    assertion(Kept == []),
    restore_robot_state(S),
    findall(M:H, ( member(M:H, Heads), \+ clause(M:H, true) ), Missed),
    clear_robot_state.

stateful_dynamic(M, H) :-
    robot_state_module(M, _, _, _),
    local_dynamic(M, H),
    H =.. [_|Args],
    maplist(=(robot_state_marker), Args).

local_dynamic(M, H) :-
    predicate_property(M:H, dynamic),
    \+ predicate_property(M:H, imported_from(_)),
    \+ predicate_property(M:H, thread_local),
    functor(H, Name, _),
    \+ sub_atom(Name, 0, _, _, '$').

% Every other dynamic predicate of a rule module is named here with why
% it is not robot-set state, so a new one must be placed on one side.
not_robot_state(house, _, "the house facts, replaced by facts:load_house/2").
not_robot_state(house_check, _, "scratch of one facts check").
not_robot_state(house_tests, test_time(_), "a house test's own clock").

test(no_unlisted_dynamic_state, Unlisted == []) :-
    module_property(robot_state, file(Ours)),
    file_directory_name(Ours, Dir),
    findall(M:Name/Arity,
            ( module_property(M, file(F)),
              file_directory_name(F, Dir),
              \+ robot_state_module(M, _, _, _),
              local_dynamic(M, H),
              \+ not_robot_state(M, H, _),
              functor(H, Name, Arity) ),
            Unlisted0),
    sort(Unlisted0, Unlisted).

test(round_trip, [D0-D1-D2-H1 == closed-open-closed-[bag1]]) :-
    clear_robot_state,
    set_door_state(door_one, closed),
    add_observed_hazard(bag1, obstacle, corridor, circle(4.0, 0.2, 0.3), 0.9),
    see_person(ana, kitchen, 1765000000.0),
    door_state(door_one, D0),
    robot_state_snapshot(S),
    clear_robot_state,
    door_state(door_one, D1),
    assertion(\+ observed_hazard(_, _, _, _, _)),
    assertion(\+ person_seen(ana, _, _)),
    restore_robot_state(S),
    door_state(door_one, D2),
    findall(I, observed_hazard(I, _, _, _, _), H1),
    assertion(person_seen(ana, kitchen, _)).

test(enrolled_people_are_robot_state, Known-After == true-false) :-
    clear_robot_state,
    enroll_person(zoe, "Zoe"),
    ( house:person(zoe, "Zoe") -> Known = true ; Known = false ),
    clear_robot_state,
    ( house:person(zoe, _) -> After = true ; After = false ).

test(declared_person_not_enrolled, Enrolled == []) :-
    clear_robot_state,
    enroll_person(ana, "Someone Else"),
    findall(P, enrolled_person(P, _), Enrolled),
    assertion(house:person(ana, _)).

test(bad_snapshot, error(type_error(robot_state_snapshot, nope))) :-
    restore_robot_state(nope).

test(unknown_module, error(existence_error(robot_state_module, nowhere))) :-
    restore_robot_state([nowhere-x]).

:- end_tests(robot_state).
