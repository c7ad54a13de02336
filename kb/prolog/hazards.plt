:- use_module(hestia_tests(testing)).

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

test(box_shape, [Origin == observed, cleanup(remove_observed_hazard(chair))]) :-
    add_observed_hazard(chair, obstacle, corridor, box(4.0, 0.2, 0.4, 0.6, 0.5, 0.8, 0.3), 0.7),
    hazard_zone(chair, _, _, box(_, _, _, _, _, _, _), Origin).

test(sphere_shape, [K == knife, cleanup(remove_observed_hazard(knife_1))]) :-
    add_observed_hazard(knife_1, knife, kitchen, sphere(-2.5, 1.0, 0.9, 0.12), 0.9),
    hazard_zone(knife_1, K, kitchen, sphere(_, _, _, _), observed).

test(bad_box, error(domain_error(hazard_shape, box(0, 0, 0, 0, 1, 1, 0)))) :-
    add_observed_hazard(x, obstacle, kitchen, box(0, 0, 0, 0, 1, 1, 0), 0.5).

test(bad_sphere, error(domain_error(hazard_shape, sphere(0, 0, 0)))) :-
    add_observed_hazard(x, knife, kitchen, sphere(0, 0, 0), 0.5).

test(nan_in_shape, fail) :-
    X is nan,
    hazard_shape(circle(X, 0, 1)).

test(unbound_shape, fail) :-
    hazard_shape(_).

test(ttl_obstacle, T == 900) :-
    hazard_ttl(obstacle, T).

test(ttl_semantic, T == 1800) :-
    hazard_ttl(knife, T).

test(marked_never_expires, S == marked) :-
    hazard_status(stove, 0, 1.0e12, [], S).

test(observed_live, [S == live(300), cleanup(remove_observed_hazard(bag))]) :-
    add_observed_hazard(bag, obstacle, corridor, circle(4.0, 0.2, 0.3), 0.8),
    hazard_status(bag, 1000, 1600, [], S).

test(observed_expired, [S == expired, cleanup(remove_observed_hazard(bag))]) :-
    add_observed_hazard(bag, obstacle, corridor, circle(4.0, 0.2, 0.3), 0.8),
    hazard_status(bag, 1000, 1900, [], S).

test(ttl_option, [S == expired, cleanup(remove_observed_hazard(bag))]) :-
    add_observed_hazard(bag, obstacle, corridor, circle(4.0, 0.2, 0.3), 0.8),
    hazard_status(bag, 1000, 1011, [ttl(10)], S).

test(ttl_float_zero, [S == expired, cleanup(remove_observed_hazard(bag))]) :-
    add_observed_hazard(bag, obstacle, corridor, circle(4.0, 0.2, 0.3), 0.8),
    hazard_status(bag, 1000, 1000, [ttl(0.0)], S).

test(ttl_negative, [error(domain_error(ttl, -1)), cleanup(remove_observed_hazard(bag))]) :-
    add_observed_hazard(bag, obstacle, corridor, circle(4.0, 0.2, 0.3), 0.8),
    hazard_status(bag, 1000, 1000, [ttl(-1)], _).

test(status_unknown, error(existence_error(hazard, nothing_here))) :-
    hazard_status(nothing_here, 0, 0, [], _).

test(room_by_region, R == bathroom) :-
    room_at(1.0, -3.0, R).

test(room_by_region_corridor, R == corridor) :-
    room_at(5.0, 0.5, R).

test(room_by_nearest_waypoint, R == bedroom) :-
    room_at(8.4, -20.0, R).

test(room_bad_x, error(type_error(number, a))) :-
    room_at(a, 0, _).

:- end_tests(hazards).
