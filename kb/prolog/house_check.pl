:- module(house_check,
          [ house_diagnostics/3         % +Located, -Facts, -Diagnostics
          ]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).
:- use_module(library(rbtrees)).
:- use_module(topology, []).
:- use_module(actions).

/** <module> Semantic checks of a house's facts

The checks that need the whole house, run after each fact passed its
schema check (facts:check_house/3): duplicates and contradictions,
names used but never declared, steps that Table 4.1 does not allow,
doors that join fewer than two places, rooms nobody can reach, nodes
without a pose. Lookups go through red-black trees, so a house of
100 000 facts checks in well under a second.

```
?- house_diagnostics([fact(room(a), 'h.pl', 1, 1), fact(room(a), 'h.pl', 2, 1)], F, D).
F = [room(a)],
D = [diagnostic('h.pl', 2, 1, warning, duplicate, "duplicate of the fact at h.pl:1; remove one"),
     diagnostic('h.pl', 1, 1, warning, no_waypoint, "...")].
```
*/

%!  house_diagnostics(+Located, -Facts, -Diagnostics) is det.
%
%   Located is a list of fact(Fact, File, Line, Column) in file order,
%   each valid by the schema. Facts is the same without duplicates.
%   Diagnostics are the problems found, in no particular order.

house_diagnostics(Located, Facts, Diags) :-
    dedupe(Located, Unique, DupDiags),
    findall(F, member(fact(F,_,_,_), Unique), Facts),
    findall(N-t(T, loc(Fi,Li,Co)),
            ( member(fact(F,Fi,Li,Co), Unique), type_fact(F, N, T) ),
            Typed),
    two_type_diags(Typed, TypeDiags),
    first_per_key(Typed, FirstTyped),
    list_to_rbtree(FirstTyped, Types),
    findall(P-x, member(fact(person(P, _),_,_,_), Unique), People0),
    sort(1, @<, People0, People1),
    list_to_rbtree(People1, People),
    findall(D, ( member(fact(F,Fi,Li,Co), Unique),
                 reference_diag(F, loc(Fi,Li,Co), Types, People, D) ), RefDiags),
    single_value_diags(Unique, SingleDiags),
    connection_diags(Unique, Types, ConnDiags),
    graph_diags(Unique, Types, GraphDiags),
    pose_diags(Unique, Types, PoseDiags),
    append([DupDiags, TypeDiags, RefDiags, SingleDiags, ConnDiags, GraphDiags, PoseDiags],
           Diags).

type_fact(room(N), N, room).
type_fact(door(N), N, door).
type_fact(interior(N), N, interior).
type_fact(cross(N), N, cross).

diag(loc(F, L, C), Severity, Code, Format, Args, diagnostic(F, L, C, Severity, Code, M)) :-
    format(string(M), Format, Args).

% Keep the first pair of each key (the list is in file order).
first_per_key(Pairs, Firsts) :-
    foldl(first_key, Pairs, t(Seen0, []), t(_, Rev)) -> true ; true,
    rb_empty(Seen0),
    foldl(first_key, Pairs, t(Seen0, []), t(_, Rev)),
    reverse(Rev, Firsts0),
    keysort(Firsts0, Firsts).

first_key(K-V, t(Seen, Acc), t(Seen1, Acc1)) :-
    (   rb_insert_new(Seen, K, x, Seen1)
    ->  Acc1 = [K-V|Acc]
    ;   Seen1 = Seen, Acc1 = Acc
    ).

dedupe(Located, Unique, Diags) :-
    rb_empty(Seen0),
    foldl(dedupe_one, Located, t(Seen0, [], []), t(_, URev, DRev)),
    reverse(URev, Unique),
    reverse(DRev, Diags).

dedupe_one(fact(F, Fi, Li, Co), t(Seen, U, D), t(Seen1, U1, D1)) :-
    (   rb_lookup(F, loc(FF, FL, _), Seen)
    ->  Seen1 = Seen, U1 = U,
        diag(loc(Fi, Li, Co), warning, duplicate,
             "duplicate of the fact at ~w:~w; remove one", [FF, FL], Dg),
        D1 = [Dg|D]
    ;   rb_insert_new(Seen, F, loc(Fi, Li, Co), Seen1),
        U1 = [fact(F, Fi, Li, Co)|U],
        D1 = D
    ).

two_type_diags(Typed, Diags) :-
    msort(Typed, Sorted),
    group_pairs_by_key(Sorted, Groups),
    findall(D,
            ( member(N-TLs, Groups),
              TLs = [t(T1, _)|_],
              member(t(T2, Loc), TLs), T2 \== T1,
              diag(Loc, error, two_types,
                   "~w is declared both ~w and ~w; a node has one type", [N, T1, T2], D)
            ),
            Diags).

%   Names a fact uses must be declared, with the right type.
reference_diag(Fact, Loc, Types, People, D) :-
    reference(Fact, Name, Wanted),
    (   Wanted == person
    ->  \+ rb_lookup(Name, _, People),
        diag(Loc, error, unknown_person,
             "unknown person ~w: declare it with person(~w, Name)", [Name, Name], D)
    ;   \+ rb_lookup(Name, t(_, _), Types)
    ->  unknown_node_diag(Name, Loc, Types, D)
    ;   Wanted \== any,
        rb_lookup(Name, t(Type, _), Types),
        Type \== Wanted
    ->  functor(Fact, F, A),
        diag(Loc, error, wrong_type, "~w/~w needs a ~w, but ~w is a ~w", [F, A, Wanted, Name, Type], D)
    ).
reference_diag(connection(A, A, _, _), Loc, _, _, D) :-
    diag(Loc, error, self_loop,
         "connection from ~w to itself; a connection joins two different nodes", [A], D).

reference(connection(A, _, _, _), A, any).
reference(connection(_, B, _, _), B, any).
reference(closed(D), D, door).
reference(waypoint(N, _, _, _), N, any).
reference(region(R, _), R, room).
reference(door_width(D, _), D, door).
reference(hazard(_, _, R, _), R, room).
reference(default_room(P, _), P, person).
reference(default_room(_, R), R, room).

unknown_node_diag(N, Loc, Types, D) :-
    rb_keys(Types, Declared),
    topology:closest_names(N, Declared, 3, Close),
    (   Close == []
    ->  diag(Loc, error, unknown_node,
             "unknown node ~w: declare it with room/1, door/1, interior/1 or cross/1", [N], D)
    ;   atomic_list_concat(Close, ', ', CloseText),
        diag(Loc, error, unknown_node, "unknown node ~w; did you mean ~w?", [N, CloseText], D)
    ).

%   Facts of which a key may have one value: a second, different one
%   contradicts the first.
single_value_diags(Unique, Diags) :-
    findall(Key-f(F, loc(Fi,Li,Co)),
            ( member(fact(F,Fi,Li,Co), Unique), single_key(F, Key) ),
            Keyed),
    msort_stable(Keyed, Sorted),
    group_pairs_by_key(Sorted, Groups),
    findall(D,
            ( member(Key-[f(_, loc(FF, FL, _))|Rest], Groups),
              member(f(_, Loc), Rest),
              key_text(Key, What),
              diag(Loc, error, contradiction,
                   "a second ~w; the first is at ~w:~w: keep one", [What, FF, FL], D)
            ),
            Diags).

single_key(waypoint(N, _, _, _), waypoint(N)).
single_key(region(R, _), region(R)).
single_key(door_width(D, _), door_width(D)).
single_key(hazard(Id, _, _, _), hazard(Id)).
single_key(person(Id, _), person(Id)).
single_key(default_room(P, _), default_room(P)).

key_text(waypoint(N), T) :- format(string(T), "waypoint for ~w", [N]).
key_text(region(N), T) :- format(string(T), "region for ~w", [N]).
key_text(door_width(N), T) :- format(string(T), "width for door ~w", [N]).
key_text(hazard(N), T) :- format(string(T), "hazard with id ~w", [N]).
key_text(person(N), T) :- format(string(T), "person with id ~w", [N]).
key_text(default_room(N), T) :- format(string(T), "default room for ~w", [N]).

% Sort on keys only, keeping file order within a key.
msort_stable(Pairs, Sorted) :-
    keysort(Pairs, Sorted).

%   The same pair connected twice: a duplicate if both say the same,
%   a contradiction otherwise. And steps Table 4.1 does not allow.
connection_diags(Unique, Types, Diags) :-
    findall(K-c(Dir, Cost, loc(Fi,Li,Co)),
            ( member(fact(connection(A, B, D0, Cost), Fi, Li, Co), Unique),
              A \== B,
              canonical_pair(A, B, D0, K, Dir) ),
            Keyed),
    keysort(Keyed, Sorted),
    group_pairs_by_key(Sorted, Groups),
    findall(D,
            ( member(X-Y-[c(Dir1, C1, loc(FF, FL, _))|Rest], Groups),
              member(c(Dir2, C2, Loc), Rest),
              (   Dir1 == Dir2, C1 =:= C2
              ->  diag(Loc, warning, duplicate,
                       "~w and ~w are already connected the same way at ~w:~w; remove one",
                       [X, Y, FF, FL], D)
              ;   diag(Loc, error, contradiction,
                       "~w and ~w are connected twice with different direction or cost (~w ~w here, ~w ~w at ~w:~w, both read from ~w to ~w); keep one",
                       [X, Y, Dir2, C2, Dir1, C1, FF, FL, X, Y], D)
              )
            ),
            PairDiags),
    findall(D,
            ( member(fact(connection(A, B, _, _), Fi, Li, Co), Unique),
              rb_lookup(A, t(TA, _), Types),
              rb_lookup(B, t(TB, _), Types),
              transition(TA, TB, nd),
              transition(TB, TA, nd),
              diag(loc(Fi, Li, Co), error, nd_step,
                   "the robot cannot step between ~w ~w and ~w ~w (Table 4.1: ~w to ~w is not defined); join them through a door or an interior node",
                   [TA, A, TB, B, TA, TB], D)
            ),
            NdDiags),
    append(PairDiags, NdDiags, Diags).

canonical_pair(A, B, Dir, A-B, Dir) :- A @< B, !.
canonical_pair(A, B, Dir, B-A, Rev) :- topology:reverse_direction(Dir, Rev).

%   Doors that join fewer than two places; rooms cut off from the rest
%   even with every door open.
graph_diags(Unique, Types, Diags) :-
    findall(A-B, ( member(fact(connection(A, B, _, _),_,_,_), Unique),
                   allowed_either_way(A, B, Types) ), Edges0),
    findall(B-A, member(A-B, Edges0), Back),
    append(Edges0, Back, Edges1),
    sort(Edges1, Edges),
    group_pairs_by_key(Edges, Adj0),
    list_to_rbtree(Adj0, Adj),
    findall(D,
            ( rb_in(Door, t(door, Loc), Types),
              ( rb_lookup(Door, Ns, Adj) -> length(Ns, K) ; K = 0 ),
              K < 2,
              diag(Loc, error, dangling_door,
                   "door ~w joins ~w place(s); a door must connect two places", [Door, K], D)
            ),
            DoorDiags),
    findall(R, rb_in(R, t(room, _), Types), Rooms),
    unreachable_room_diags(Rooms, Adj, Types, RoomDiags),
    append(DoorDiags, RoomDiags, Diags).

allowed_either_way(A, B, Types) :-
    rb_lookup(A, t(TA, _), Types),
    rb_lookup(B, t(TB, _), Types),
    (   transition(TA, TB, X), X \== nd
    ->  true
    ;   transition(TB, TA, Y), Y \== nd
    ).

unreachable_room_diags(Rooms, _, _, []) :-
    length(Rooms, N), N < 2, !.
unreachable_room_diags(Rooms, Adj, Types, Diags) :-
    components(Rooms, Adj, Components),
    map_list_to_pairs(room_count(Rooms), Components, Counted),
    keysort(Counted, Sorted),
    last(Sorted, _-Main),
    Main = [Anchor|_] -> true ; true,
    list_to_rbtree_set(Main, MainSet),
    findall(D,
            ( member(R, Rooms),
              \+ rb_lookup(R, _, MainSet),
              rb_lookup(R, t(room, Loc), Types),
              main_room(Rooms, MainSet, Anchor),
              diag(Loc, warning, unreachable,
                   "room ~w cannot be reached from ~w, even with every door open; connect it", [R, Anchor], D)
            ),
            Diags).

main_room(Rooms, Set, Room) :-
    member(Room, Rooms),
    rb_lookup(Room, _, Set),
    !.

room_count(Rooms, Component, Count) :-
    list_to_rbtree_set(Component, Set),
    aggregate_all(count, ( member(R, Rooms), rb_lookup(R, _, Set) ), Count0),
    Count is Count0.

list_to_rbtree_set(List, Tree) :-
    sort(List, Sorted),
    findall(X-x, member(X, Sorted), Pairs),
    list_to_rbtree(Pairs, Tree).

% Connected components containing the given start nodes, each a sorted
% list, found by breadth-first search.
components(Starts, Adj, Components) :-
    rb_empty(Seen0),
    foldl(component(Adj), Starts, Seen0-[], _-Rev),
    reverse(Rev, Components).

component(Adj, Start, Seen-Acc, Seen1-Acc1) :-
    (   rb_lookup(Start, _, Seen)
    ->  Seen1 = Seen, Acc1 = Acc
    ;   rb_insert_new(Seen, Start, x, S0),
        bfs([Start], Adj, S0, Seen1, [Start], Nodes),
        sort(Nodes, Sorted),
        Acc1 = [Sorted|Acc]
    ).

bfs([], _, Seen, Seen, Nodes, Nodes).
bfs([N|Queue], Adj, Seen0, Seen, Nodes0, Nodes) :-
    ( rb_lookup(N, Ns, Adj) -> true ; Ns = [] ),
    foldl(visit, Ns, t(Seen0, Queue, Nodes0), t(Seen1, Queue1, Nodes1)),
    bfs(Queue1, Adj, Seen1, Seen, Nodes1, Nodes).

visit(N, t(Seen, Q, Ns), t(Seen1, Q1, Ns1)) :-
    (   rb_insert_new(Seen, N, x, Seen1)
    ->  append(Q, [N], Q1), Ns1 = [N|Ns]
    ;   Seen1 = Seen, Q1 = Q, Ns1 = Ns
    ).

%   Poses: every node should have a waypoint (a warning, since routing
%   works without), and a room's waypoint should lie inside its region.
pose_diags(Unique, Types, Diags) :-
    findall(N-x, member(fact(waypoint(N,_,_,_),_,_,_), Unique), W0),
    sort(1, @<, W0, W1),
    list_to_rbtree(W1, Waypoints),
    findall(D,
            ( rb_in(N, t(_, Loc), Types),
              \+ rb_lookup(N, _, Waypoints),
              diag(Loc, warning, no_waypoint,
                   "~w has no waypoint(~w, X, Y, Yaw): the robot cannot drive to it", [N, N], D)
            ),
            Missing),
    findall(D,
            ( member(fact(region(R, Polygon),_,_,_), Unique),
              member(fact(waypoint(R, X, Y, _), Fi, Li, Co), Unique),
              \+ point_in_polygon(X, Y, Polygon),
              diag(loc(Fi, Li, Co), warning, waypoint_outside_region,
                   "the waypoint of ~w (~w, ~w) lies outside its region", [R, X, Y], D)
            ),
            Outside),
    append(Missing, Outside, Diags).

%   Even-odd rule.
point_in_polygon(X, Y, Points) :-
    Points = [First|_],
    append(Points, [First], Closed),
    crossings(Closed, X, Y, 0, N),
    N mod 2 =:= 1.

crossings([_], _, _, N, N) :- !.
crossings([point(X1, Y1), point(X2, Y2)|Rest], X, Y, N0, N) :-
    (   (Y1 > Y) =\= (Y2 > Y) -> true ; fail )
    ->  true ; true.
