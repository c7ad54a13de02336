:- use_module(hestia_tests(testing)).
:- use_module(library(random)).
:- use_module(library(assoc)).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(library(yall)).
:- use_module(library(pairs)).
:- use_module(library(aggregate)).

% Two routes of equal cost and length from a to b, through d1/i1 and
% through d2/i2; and a cheaper-looking detour c with more steps.
tie_house("room(a). room(b). door(d1). door(d2). interior(i1). interior(i2).
connection(a, d2, east, 1). connection(d2, i2, east, 1). connection(i2, b, east, 1).
connection(a, d1, north, 1). connection(d1, i1, north, 1). connection(i1, b, north, 1).
").
tie_house_reordered("interior(i2). interior(i1). door(d2). door(d1). room(b). room(a).
connection(i1, b, north, 1). connection(d1, i1, north, 1). connection(a, d1, north, 1).
connection(i2, b, east, 1). connection(d2, i2, east, 1). connection(a, d2, east, 1).
").

tie_house :- tie_house(T), load_test_house(T).

:- begin_tests(routing, [setup(thesis_house), cleanup(reset_doors)]).

test(route_term, Cost == 700) :-
    route(kitchen, bedroom, route(_, _, _, Cost)).

test(unknown_from, error(existence_error(node, kitchn))) :-
    route(kitchn, bedroom, _).

test(unknown_to, error(existence_error(node, bedrom))) :-
    route(kitchen, bedrom, _).

test(unbound, error(instantiation_error)) :-
    route(_, bedroom, _).

test(closed_option, fail) :-
    route(living_room, kitchen, _, [closed([door_one])]).

test(closed_option_leaves_state, S == open) :-
    route(living_room, kitchen, _, [closed([door_one])]) -> true ; door_state(door_one, S).

test(open_option_overrides_state, [Cost == 600, cleanup(reset_doors)]) :-
    set_door_state(door_one, closed),
    route(living_room, kitchen, route(_, _, _, Cost), [open([door_one])]).

test(closed_target_door, [fail, cleanup(reset_doors)]) :-
    set_door_state(door_one, closed),
    route(kitchen, door_one, _).

test(closed_source_door, [fail, cleanup(reset_doors)]) :-
    set_door_state(door_one, closed),
    route(door_one, kitchen, _).

test(unknown_door_penalised, [Cost == 800, cleanup(reset_doors)]) :-
    set_door_state(door_four, unknown),
    route(kitchen, bedroom, route(_, _, _, Cost)).

test(unknown_door_custom_penalty, [Cost == 705, cleanup(reset_doors)]) :-
    set_door_state(door_four, unknown),
    route(kitchen, bedroom, route(_, _, _, Cost), [unknown_door_penalty(5)]).

test(unknown_door_forbidden, [fail, cleanup(reset_doors)]) :-
    set_door_state(door_four, unknown),
    route(kitchen, bedroom, _, [unknown_doors(forbid)]).

test(float_penalty_gives_float_cost, [Cost =:= 700.5, cleanup(reset_doors)]) :-
    set_door_state(door_four, unknown),
    route(kitchen, bedroom, route(_, _, _, Cost), [unknown_door_penalty(0.5)]),
    float(Cost).

test(bad_option, error(domain_error(route_option, fast))) :-
    route(kitchen, bedroom, _, [fast]).

test(bad_policy, error(domain_error(unknown_doors_policy, maybe))) :-
    route(kitchen, bedroom, _, [unknown_doors(maybe)]).

test(negative_penalty, error(domain_error(non_negative_penalty, -1))) :-
    route(kitchen, bedroom, _, [unknown_door_penalty(-1)]).

test(closed_option_not_a_door, error(existence_error(door, kitchen))) :-
    route(kitchen, bedroom, _, [closed([kitchen])]).

test(reachable_all, N == 12) :-
    reachable(kitchen, Nodes),
    length(Nodes, N).

test(reachable_closed, [Nodes == [kitchen], cleanup(reset_doors)]) :-
    set_door_state(door_one, closed),
    reachable(kitchen, Nodes).

test(reachable_sorted, Nodes == Sorted) :-
    reachable(bedroom, Nodes),
    sort(Nodes, Sorted).

test(no_blockers_when_route, Doors == []) :-
    route_blockers(kitchen, bedroom, Doors).

test(one_blocker, [Doors == [door_one], cleanup(reset_doors)]) :-
    set_door_state(door_one, closed),
    route_blockers(living_room, kitchen, Doors).

test(two_blockers, [all(Doors == [[door_one, door_two]]), cleanup(reset_doors)]) :-
    set_door_state(door_one, closed),
    set_door_state(door_two, closed),
    route_blockers(living_room, kitchen, Doors).

test(blockers_opening_gives_route, [true, cleanup(reset_doors)]) :-
    set_door_state(door_one, closed),
    set_door_state(door_four, closed),
    route_blockers(bedroom, kitchen, Doors),
    route(bedroom, kitchen, _, [open(Doors)]).

test(state_change_seen_by_next_query, [C1-F == 600-failed, cleanup(reset_doors)]) :-
    route(living_room, kitchen, route(_, _, _, C1)),
    set_door_state(door_one, closed),
    ( route(living_room, kitchen, _) -> F = routed ; F = failed ).

% The graph mirrors the facts however they change, even by a direct
% assert (the console forbids that, but the rules must not go stale).
test(direct_assert_seen, [C0-C1 == 300-100, cleanup(thesis_house)]) :-
    route(kitchen, corridor, route(_, _, _, C0)),
    assertz(house:connection(kitchen, corridor, east, 100)),
    route(kitchen, corridor, route(_, _, _, C1)).

:- end_tests(routing).

:- begin_tests(routing_ties, [setup(tie_house), cleanup(thesis_house)]).

test(tie_first_name_wins, Path == [a, d1, i1, b]) :-
    route(a, b, route(Path, _, _, _)).

test(tie_independent_of_fact_order, Path == [a, d1, i1, b]) :-
    tie_house_reordered(T),
    load_test_house(T),
    route(a, b, route(Path, _, _, _)).

test(tie_unknown_penalty_breaks_it, [Path == [a, d2, i2, b], cleanup(reset_doors)]) :-
    tie_house,
    set_door_state(d1, unknown),
    route(a, b, route(Path, _, _, _)).

test(blockers_alternatives, [all(Doors == [[d1], [d2]]), cleanup(reset_doors)]) :-
    tie_house,
    set_door_state(d1, closed),
    set_door_state(d2, unknown),
    route_blockers(a, b, Doors, [unknown_doors(forbid)]).

test(fewer_steps_win_a_cost_tie, Path == [a, d3, b]) :-
    load_test_house("room(a). room(b). door(d1). door(d3). interior(i1).
                     connection(a, d1, east, 1). connection(d1, i1, east, 1).
                     connection(i1, b, east, 2). connection(a, d3, north, 2).
                     connection(d3, b, north, 2)."),
    route(a, b, route(Path, _, _, _)).

% A hall reached through interiors, with a longer way round through a door.
hall_house :-
    load_test_house("room(a). room(b). room(hall). door(d). interior(i1). interior(i2).
                     connection(a, i1, east, 100). connection(i1, hall, east, 100).
                     connection(hall, i2, east, 100). connection(i2, b, east, 100).
                     connection(a, d, south, 300). connection(d, b, east, 300).").

test(avoid_goes_round_a_room, Path-Cost == [a, d, b]-600) :-
    hall_house,
    route(a, b, route(Path, _, _, Cost), [avoid([hall])]).

test(avoid_never_drops_from_or_to, Path == [a, i1, hall]) :-
    hall_house,
    route(a, hall, route(Path, _, _, _), [avoid([hall, a])]).

test(avoid_with_no_way_round, fail) :-
    hall_house,
    route(a, b, _, [avoid([hall, d])]).

test(avoid_in_reachable_and_blockers, [true(Nodes-Doors == [a, b, d, i1, i2]-[d])]) :-
    hall_house,
    reachable(a, Nodes, [avoid([hall])]),
    route_blockers(a, b, Doors, [avoid([hall]), closed([d])]).

test(avoid_unknown_node, error(existence_error(node, hal), _)) :-
    hall_house,
    route(a, b, _, [avoid([hal])]).

test(disconnected_no_blockers, fail) :-
    load_test_house("room(a). room(b). room(c). door(d).
                     connection(a, d, east, 1). connection(d, b, east, 1)."),
    route_blockers(a, c, _).

:- end_tests(routing_ties).

% Property: on random houses, the foreign Dijkstra agrees with a plain
% Bellman-Ford written here over edge/4, step_action/3 and door states.
%   The houses pass the facts checker: no ND steps, each pair connected
%   once, and no door joining fewer than two places (such doors are
%   dropped, repeatedly, since dropping one may strand another).
random_house(Seed, Text) :-
    set_random(seed(Seed)),
    N = 30,
    numlist(1, N, Is),
    maplist(random_node, Is, Nodes),
    findall(c(P, Q, D, Cost),
            ( between(1, 70, _),
              random_member(A-TA, Nodes), random_member(B-TB, Nodes), A \== B,
              transition(TA, TB, Act), Act \== nd,
              msort([A, B], [P, Q]),
              random_member(D, [north, south, east, west]),
              random_between(1, 9, Cost) ),
            Conns0),
    sort(1, @<, Conns0, Conns1),
    one_per_pair(Conns1, Conns2),
    drop_dangling_doors(Nodes, Conns2, Nodes1, Conns),
    findall(S, ( member(Name-Type, Nodes1), format(string(S), "~w(~w).~n", [Type, Name]) ), Decls),
    findall(S, ( member(c(A, B, D, C), Conns),
                 format(string(S), "connection(~w, ~w, ~w, ~w).~n", [A, B, D, C]) ), ConnLines),
    findall(S, ( member(Name-door, Nodes1), random(X), X < 0.2,
                 format(string(S), "closed(~w).~n", [Name]) ), Closed),
    append([Decls, ConnLines, Closed], Lines),
    atomic_list_concat(Lines, Text).

node_in(Names, N-_) :- memberchk(N, Names).
touches(Names, c(A, B, _, _)) :- ( memberchk(A, Names) ; memberchk(B, Names) ), !.

one_per_pair(Conns, Unique) :-
    findall((P-Q)-C, ( member(C, Conns), C = c(P, Q, _, _) ), Keyed),
    keysort(Keyed, Sorted),
    group_pairs_by_key(Sorted, Groups),
    findall(C, member(_-[C|_], Groups), Unique).

drop_dangling_doors(Nodes, Conns, NodesOut, ConnsOut) :-
    findall(D, ( member(D-door, Nodes),
                 aggregate_all(count, ( member(c(A, B, _, _), Conns), ( A == D ; B == D ) ), K),
                 K < 2 ),
            Dangling),
    (   Dangling == []
    ->  NodesOut = Nodes, ConnsOut = Conns
    ;   exclude(node_in(Dangling), Nodes, Nodes1),
        exclude(touches(Dangling), Conns, Conns1),
        drop_dangling_doors(Nodes1, Conns1, NodesOut, ConnsOut)
    ).

random_node(I, Name-Type) :-
    random_member(Type, [room, door, door, interior, cross]),
    format(atom(Name), "n~w", [I]).

reference_costs(From, Costs) :-
    findall(A-B-C, allowed_step(A, B, C), Steps),
    list_to_assoc([From-0], D0),
    aggregate_all(count, node(_), N),
    relax(N, Steps, D0, Costs).

allowed_step(A, B, C) :-
    edge(A, B, _, C),
    step_action(A, B, _),
    \+ closed_door(A),
    \+ closed_door(B).

closed_door(N) :-
    house:door(N),
    door_state(N, closed).

relax(0, _, D, D) :- !.
relax(K, Steps, D0, D) :-
    foldl(relax_step, Steps, D0, D1),
    K1 is K - 1,
    (   D1 == D0 -> D = D1 ; relax(K1, Steps, D1, D) ).

relax_step(A-B-C, D0, D) :-
    (   get_assoc(A, D0, DA)
    ->  New is DA + C,
        (   get_assoc(B, D0, DB), DB =< New
        ->  D = D0
        ;   put_assoc(B, D0, New, D)
        )
    ;   D = D0
    ).

house_agrees(Seed) :-
    random_house(Seed, Text),
    load_test_house(Text),
    forall(node(From),
           ( reference_costs(From, Ref),
             forall(node(To),
                    (   route(From, To, route(P, _, _, Cost))
                    ->  get_assoc(To, Ref, RefCost),
                        assertion(Cost =:= RefCost),
                        assertion(P = [From|_]), last(P, To)
                    ;   \+ closed_door(From), From \== To
                    ->  assertion(\+ get_assoc(To, Ref, _))
                    ;   true
                    ))
           )).

:- begin_tests(routing_property, [cleanup(thesis_house)]).

test(random_houses_agree_with_bellman_ford, forall(between(1, 8, Seed))) :-
    house_agrees(Seed).

:- end_tests(routing_property).
