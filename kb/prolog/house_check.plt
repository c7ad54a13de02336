:- use_module(hestia_tests(testing)).

%   codes_of(+Text, -Codes): the diagnostic codes of Text as a facts file,
%   in file order.
codes_of(Text, Codes) :-
    setup_call_cleanup(tmp_file_stream(text, F, Out), write(Out, Text), close(Out)),
    call_cleanup(check_house([F], _, Ds), delete_file(F)),
    findall(C, member(diagnostic(_, _, _, _, C, _), Ds), Codes).

%   diag_of(+Text, +Code, -Line, -Message): the first diagnostic Code.
diag_of(Text, Code, Line, Message) :-
    setup_call_cleanup(tmp_file_stream(text, F, Out), write(Out, Text), close(Out)),
    call_cleanup(check_house([F], _, Ds), delete_file(F)),
    once(member(diagnostic(_, Line, _, _, Code, Message), Ds)).

% A small valid house with poses, used as the base of edits below.
base("room(a). room(b). door(d). interior(i).
connection(a, d, east, 1). connection(d, i, east, 1). connection(i, b, east, 1).
waypoint(a, 0, 0, 0). waypoint(d, 1, 0, 0). waypoint(i, 2, 0, 0). waypoint(b, 3, 0, 0).
").

with_base(Extra, Text) :-
    base(B),
    string_concat(B, Extra, Text).

:- begin_tests(house_check).

test(base_clean, Codes == []) :-
    base(T), codes_of(T, Codes).

test(reversed_duplicate_warns, Codes == [duplicate]) :-
    with_base("connection(d, a, west, 1).\n", T), codes_of(T, Codes).

test(contradicting_direction, [Line-Codes == 4-[contradiction]]) :-
    with_base("connection(d, a, east, 1).\n", T),
    codes_of(T, Codes),
    diag_of(T, contradiction, Line, _).

test(contradicting_cost_names_both, true(sub_string(M, _, _, _, ":2,"))) :-
    with_base("connection(a, d, east, 5).\n", T),
    diag_of(T, contradiction, _, M).

test(nd_step, Codes == [no_waypoint, nd_step]) :-
    with_base("cross(x). connection(a, x, north, 1).\n", T), codes_of(T, Codes).

test(dangling_door, Codes == [unreachable, dangling_door]) :-
    with_base("room(c). door(e). connection(c, e, south, 1). waypoint(c, 9, 9, 0). waypoint(e, 9, 8, 0).\n", T),
    codes_of(T, Codes).

test(unreachable_room_names_anchor, true(sub_string(M, _, _, _, "from a"))) :-
    with_base("room(c). waypoint(c, 9, 9, 0).\n", T),
    diag_of(T, unreachable, _, M).

test(closed_door_still_counts_as_joined, Codes == []) :-
    with_base("closed(d).\n", T), codes_of(T, Codes).

test(no_waypoint_warning, Codes == [no_waypoint]) :-
    codes_of("room(a). room(b). door(d). connection(a, d, east, 1). connection(d, b, east, 1).
              waypoint(a, 0, 0, 0). waypoint(d, 1, 0, 0).\n", Codes).

test(second_waypoint_contradicts, Codes == [contradiction]) :-
    with_base("waypoint(a, 5, 5, 0).\n", T), codes_of(T, Codes).

test(waypoint_unknown_node, Codes == [unknown_node]) :-
    with_base("waypoint(zz, 5, 5, 0).\n", T), codes_of(T, Codes).

test(region_needs_room, Codes == [wrong_type]) :-
    with_base("region(d, [point(0,0), point(1,0), point(1,1)]).\n", T), codes_of(T, Codes).

test(region_too_few_points, Codes == [type]) :-
    with_base("region(a, [point(0,0), point(1,0)]).\n", T), codes_of(T, Codes).

test(waypoint_outside_region, Codes == [waypoint_outside_region]) :-
    with_base("region(a, [point(5,5), point(6,5), point(6,6), point(5,6)]).\n", T),
    codes_of(T, Codes).

test(waypoint_inside_region, Codes == []) :-
    with_base("region(a, [point(-1,-1), point(0.5,-1), point(0.5,1), point(-1,1)]).\n", T),
    codes_of(T, Codes).

test(door_width_needs_door, Codes == [wrong_type]) :-
    with_base("door_width(a, 0.9).\n", T), codes_of(T, Codes).

test(door_width_positive, Codes == [type]) :-
    with_base("door_width(d, 0).\n", T), codes_of(T, Codes).

test(hazard_ok, Codes == []) :-
    with_base("hazard(h1, stove, a, circle(0.5, 0.5, 0.3)).\n", T), codes_of(T, Codes).

test(hazard_bad_shape, Codes == [type]) :-
    with_base("hazard(h1, stove, a, square(1)).\n", T), codes_of(T, Codes).

test(hazard_radius_positive, Codes == [type]) :-
    with_base("hazard(h1, stove, a, circle(0.5, 0.5, -1)).\n", T), codes_of(T, Codes).

test(hazard_unknown_room_suggests, true(sub_string(M, _, _, _, "did you mean kitchen"))) :-
    with_base("room(kitchen). waypoint(kitchen, 0, 0, 0). hazard(h1, stove, kitchn, circle(0, 0, 1)).\n", T),
    diag_of(T, unknown_node, _, M).

test(person_and_default_room, Codes == []) :-
    with_base("person(ana, \"Ana\"). default_room(ana, b).\n", T), codes_of(T, Codes).

test(default_room_unknown_person, Codes == [unknown_person]) :-
    with_base("default_room(bob, b).\n", T), codes_of(T, Codes).

test(default_room_not_a_room, Codes == [wrong_type]) :-
    with_base("person(ana, 'Ana'). default_room(ana, d).\n", T), codes_of(T, Codes).

test(person_twice, Codes == [contradiction]) :-
    with_base("person(ana, 'Ana'). person(ana, 'Anna').\n", T), codes_of(T, Codes).

test(map_resolved_relative_to_file, true(sub_atom(Abs, _, _, 0, '/maps/house.yaml'))) :-
    with_base("map('maps/house.yaml').\n", T),
    setup_call_cleanup(tmp_file_stream(text, F, Out), write(Out, T), close(Out)),
    call_cleanup(check_house([F], Facts, _), delete_file(F)),
    memberchk(map(Abs), Facts),
    file_directory_name(F, Dir),
    sub_atom(Abs, 0, _, _, Dir).

test(second_map_contradicts, Codes == [contradiction]) :-
    with_base("map('a.yaml'). map('b.yaml').\n", T), codes_of(T, Codes).

test(nan_rejected, Codes == [type]) :-
    with_base("waypoint(zz, nan, 0, 0).\n", T), codes_of(T, Codes).

:- end_tests(house_check).
