:- use_module(hestia_tests(testing)).
:- use_module(objects).

:- begin_tests(objects, [setup(thesis_house), cleanup(replace_objects([]))]).

test(replace_and_query, Ids == [kettle_1, microwave_1]) :-
    replace_objects([object(microwave_1, microwave, kitchen, aabb(-3, 1, 0.9, -2.6, 1.4, 1.2)),
                     object(kettle_1, kettle, kitchen, aabb(-3.5, 1, 0.9, -3.3, 1.2, 1.1)),
                     object(lamp_1, lamp, unknown, aabb(20, 20, 0, 20.5, 20.5, 1))]),
    objects_in(kitchen, Ids).

test(replaced_as_a_whole, Ids == [tv_1]) :-
    replace_objects([object(microwave_1, microwave, kitchen, aabb(-3, 1, 0.9, -2.6, 1.4, 1.2))]),
    replace_objects([object(tv_1, tv, living_room, aabb(6, 4, 0.5, 7, 4.2, 1.2))]),
    findall(I, object(I, _, _, _), Ids).

test(unknown_room, error(existence_error(node, kitchn), _)) :-
    replace_objects([object(a_1, a, kitchn, aabb(0, 0, 0, 1, 1, 1))]).

test(bad_box_keeps_the_map, [true(Ids == [tv_1])]) :-
    replace_objects([object(tv_1, tv, living_room, aabb(6, 4, 0.5, 7, 4.2, 1.2))]),
    catch(replace_objects([object(b_1, b, kitchen, aabb(1, 0, 0, 0, 1, 1))]), error(domain_error(object_box, _), _), true),
    findall(I, object(I, _, _, _), Ids).

:- end_tests(objects).
