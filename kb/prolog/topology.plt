:- use_module(hestia_tests(testing)).

:- begin_tests(topology, [setup(thesis_house)]).

test(node_count, N == 12) :-
    aggregate_all(count, node(_), N).

test(nodes_sorted_once, Nodes == Sorted) :-
    findall(X, node(X), Nodes),
    sort(Nodes, Sorted).

test(node_type, [nondet, T == interior]) :-
    node_type(interior_corridor_two, T).

test(edge_forward, [nondet, Dir-Cost == east-100]) :-
    edge(kitchen, door_one, Dir, Cost).

test(edge_reversed, Dir-Cost == west-100) :-
    edge(door_one, kitchen, Dir, Cost).

test(edge_reversed_north_south, Dir == north) :-
    edge(bathroom, door_three, Dir, _).

test(edges_both_ways, N == 22) :-
    aggregate_all(count, edge(_, _, _, _), N).

test(reverse_direction_involution, fail) :-
    direction(D),
    reverse_direction(D, R),
    \+ reverse_direction(R, D).

test(must_be_node_ok) :-
    must_be_node(kitchen).

test(must_be_node_unknown, error(existence_error(node, kitchn))) :-
    must_be_node(kitchn).

test(unknown_message_suggests, true(sub_string(Msg, _, _, _, "kitchen"))) :-
    catch(must_be_node(kitchn), error(_, context(_, Msg)), true).

test(must_be_node_type, error(type_error(atom, 42))) :-
    must_be_node(42).

test(must_be_node_unbound, error(instantiation_error)) :-
    must_be_node(_).

test(closest_nodes, Nodes == [interior_corridor_one, interior_corridor_two]) :-
    closest_nodes(interior_corridor_on, 2, Nodes).

test(closest_nodes_limit, Nodes == [door_one]) :-
    closest_nodes(door_on, 3, Nodes).

test(closest_none_for_wild_guess, Nodes == []) :-
    closest_nodes(zzzzzzzzzzzz, 3, Nodes).

test(must_be_door_rejects_room, error(existence_error(door, kitchen))) :-
    must_be_door(kitchen).

:- end_tests(topology).
