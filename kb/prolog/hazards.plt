:- use_module(testing).

:- begin_tests(hazards, [setup(thesis_house), cleanup(retractall(hazards:observed_hazard(_,_,_,_,_)))]).

test(marked_from_facts, Kind-Room-Origin == stove-kitchen-marked) :-
    hazard_zone(stove, Kind, Room, _, Origin).

test(observed_added, [Origin-C == observed-0.8, cleanup(remove_observed_hazard(bag))]) :-
    add_observed_hazard(bag, obstacle, corridor, circle(4.0, 0.2, 0.3), 0.8),
    hazard_zone(bag, _, _, _, Origin),
    observed_hazard(bag, _, _, _, C).

test(replace_keeps_one, [N == 1, cleanup(remove_observed_hazard(bag))]) :-
    add_observed_hazard(bag, obstacle, corridor, circle(4.0, 0.2, 0.3), 0.8),
    add_observed_hazard(bag, obstacle, corridor, circle(4.5, 0.2, 0.3), 0.9),
    aggregate_all(count, observed_hazard(bag, _, _, _, _), N).

test(remove_absent, fail) :-
    remove_observed_hazard(nothing_here).

test(unknown_room, error(existence_error(node, hall))) :-
    add_observed_hazard(x, obstacle, hall, circle(0, 0, 1), 0.5).

test(bad_shape, error(domain_error(hazard_shape, circle(0, 0, 0)))) :-
    add_observed_hazard(x, obstacle, kitchen, circle(0, 0, 0), 0.5).

test(bad_confidence, error(domain_error(confidence, 2))) :-
    add_observed_hazard(x, obstacle, kitchen, circle(0, 0, 1), 2).

test(marked_not_overwritten, error(permission_error(modify, hazard, stove))) :-
    add_observed_hazard(stove, obstacle, kitchen, circle(0, 0, 1), 0.5).

:- end_tests(hazards).
