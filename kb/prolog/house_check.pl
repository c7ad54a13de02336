:- module(house_check,
          [ house_diagnostics/3         % +Located, -Facts, -Diagnostics
          ]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).
:- use_module(library(aggregate)).
:- use_module(topology, []).
:- use_module(actions).

/** <module> Semantic checks of a house's facts

The checks that need the whole house, run after each fact passed its
schema check (facts:check_house/3): duplicates and contradictions,
names used but never declared, steps that Table 4.1 does not allow,
doors that join fewer than two places, rooms nobody can reach, nodes
without a pose, a connection's direction that its waypoints contradict. Lookups go through thread-local tables indexed by
SWI-Prolog's clause indexing (hash tables in C): measured, this is
several times faster than red-black trees for a 10 000-node house.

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

:- thread_local
    declared/3,                 % Node, Type, Loc: first declaration
    person_id/1,                % Id
    task_id/1,                  % Id
    adjacent/2,                 % A, B: an allowed step, both ways
    visited/1,                  % Node: found by the component search
    waypoint_at/4.              % Node, X, Y, Loc: first waypoint

house_diagnostics(Located, Facts, Diags) :-
    setup_call_cleanup(
        clear_tables,
        diagnostics(Located, Facts, Diags),
        clear_tables).

clear_tables :-
    retractall(declared(_, _, _)),
    retractall(person_id(_)),
    retractall(task_id(_)),
    retractall(adjacent(_, _)),
    retractall(visited(_)),
    retractall(waypoint_at(_, _, _, _)).

diagnostics(Located, Facts, Diags) :-
    dedupe(Located, Unique, DupDiags),
    findall(F, member(fact(F,_,_,_), Unique), Facts),
    declare_nodes(Unique, TypeDiags),
    forall(member(fact(person(P, _),_,_,_), Unique), assertz(person_id(P))),
    forall(member(fact(task(T, _, _, _, _),_,_,_), Unique), assertz(task_id(T))),
    forall(( member(fact(waypoint(N,X,Y,_),Fi,Li,Co), Unique), \+ waypoint_at(N, _, _, _) ),
           assertz(waypoint_at(N, X, Y, loc(Fi,Li,Co)))),
    findall(D, ( member(fact(F,Fi,Li,Co), Unique),
                 reference_diag(F, loc(Fi,Li,Co), D) ), RefDiags),
    single_value_diags(Unique, SingleDiags),
    connection_diags(Unique, ConnDiags),
    graph_diags(Unique, GraphDiags),
    pose_diags(Unique, PoseDiags),
    bearing_diags(Unique, BearingDiags),
    append([DupDiags, TypeDiags, RefDiags, SingleDiags, ConnDiags, GraphDiags, PoseDiags,
            BearingDiags],
           Diags).

type_fact(room(N), N, room).
type_fact(door(N), N, door).
type_fact(interior(N), N, interior).
type_fact(cross(N), N, cross).

diag(loc(F, L, C), Severity, Code, Format, Args, diagnostic(F, L, C, Severity, Code, M)) :-
    format(string(M), Format, Args).

%   Exact duplicates: sort numbered facts so equal ones are adjacent, the
%   first in file order leading.
dedupe(Located, Unique, Diags) :-
    foldl(number_fact, Located, Numbered, 0, _),
    msort(Numbered, Sorted),
    dupes(Sorted, none, Kept, Diags),
    keysort(Kept, ByIndex),
    pairs_values(ByIndex, Unique).

number_fact(fact(F, Fi, Li, Co), F-(I-loc(Fi, Li, Co)), I0, I) :-
    I is I0 + 1.

dupes([], _, [], []).
dupes([F-(I-Loc)|T], Prev, Kept, Diags) :-
    (   Prev = F-loc(PF, PL, _)
    ->  Kept = Kept1,
        diag(Loc, warning, duplicate, "duplicate of the fact at ~w:~w; remove one", [PF, PL], D),
        Diags = [D|Diags1],
        Prev1 = Prev
    ;   Loc = loc(Fi, Li, Co),
        Kept = [I-fact(F, Fi, Li, Co)|Kept1],
        Diags = Diags1,
        Prev1 = F-Loc
    ),
    dupes(T, Prev1, Kept1, Diags1).

%   The first declaration of a node wins; a later one with another type
%   is an error.
declare_nodes(Unique, Diags) :-
    foldl(declare_node, Unique, Diags0, []),
    Diags = Diags0.

declare_node(fact(F, Fi, Li, Co), Diags, Tail) :-
    (   type_fact(F, N, T)
    ->  (   declared(N, T0, _)
        ->  (   T0 == T
            ->  Diags = Tail
            ;   diag(loc(Fi, Li, Co), error, two_types,
                     "~w is declared both ~w and ~w; a node has one type", [N, T0, T], D),
                Diags = [D|Tail]
            )
        ;   assertz(declared(N, T, loc(Fi, Li, Co))),
            Diags = Tail
        )
    ;   Diags = Tail
    ).

%   Names a fact uses must be declared, with the right type.
reference_diag(Fact, Loc, D) :-
    reference(Fact, Name, Wanted),
    (   Wanted == person
    ->  \+ person_id(Name),
        diag(Loc, error, unknown_person,
             "unknown person ~w: declare it with person(~w, Name)", [Name, Name], D)
    ;   Wanted == task
    ->  \+ task_id(Name),
        diag(Loc, error, unknown_task,
             "unknown task ~w: declare it with task(~w, Person, Activity, Room, Schedule)", [Name, Name], D)
    ;   \+ declared(Name, _, _)
    ->  unknown_node_diag(Name, Loc, D)
    ;   Wanted \== any,
        declared(Name, Type, _),
        Type \== Wanted
    ->  functor(Fact, F, A),
        diag(Loc, error, wrong_type, "~w/~w needs a ~w, but ~w is a ~w", [F, A, Wanted, Name, Type], D)
    ).
reference_diag(connection(A, A, _, _), Loc, D) :-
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
reference(task(_, P, _, _, _), P, person).
reference(task(_, _, _, R, _), R, room).
reference(task_duration(T, _), T, task).
reference(task_priority(T, _), T, task).
reference(task_reminder(T, _), T, task).

unknown_node_diag(N, Loc, D) :-
    findall(K, declared(K, _, _), Declared),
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
    keysort(Keyed, Sorted),                 % stable: file order within a key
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
single_key(map(_), map).
single_key(task(Id, _, _, _, _), task(Id)).
single_key(task_duration(Id, _), task_duration(Id)).
single_key(task_priority(Id, _), task_priority(Id)).
single_key(task_reminder(Id, _), task_reminder(Id)).
single_key(timezone(_), timezone).

key_text(waypoint(N), T) :- format(string(T), "waypoint for ~w", [N]).
key_text(region(N), T) :- format(string(T), "region for ~w", [N]).
key_text(door_width(N), T) :- format(string(T), "width for door ~w", [N]).
key_text(hazard(N), T) :- format(string(T), "hazard with id ~w", [N]).
key_text(person(N), T) :- format(string(T), "person with id ~w", [N]).
key_text(default_room(N), T) :- format(string(T), "default room for ~w", [N]).
key_text(map, "map/1 fact").
key_text(timezone, "timezone/1 fact").
key_text(task(N), T) :- format(string(T), "task with id ~w", [N]).
key_text(task_duration(N), T) :- format(string(T), "duration for task ~w", [N]).
key_text(task_priority(N), T) :- format(string(T), "priority for task ~w", [N]).
key_text(task_reminder(N), T) :- format(string(T), "reminder for task ~w", [N]).

%   The same pair connected twice: a duplicate if both say the same,
%   a contradiction otherwise. And steps Table 4.1 does not allow.
connection_diags(Unique, Diags) :-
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
              declared(A, TA, _),
              declared(B, TB, _),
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
graph_diags(Unique, Diags) :-
    forall(( member(fact(connection(A, B, _, _),_,_,_), Unique),
             A \== B,
             allowed_either_way(A, B) ),
           ( assertz(adjacent(A, B)), assertz(adjacent(B, A)) )),
    findall(D,
            ( declared(Door, door, Loc),
              ( setof(X, adjacent(Door, X), Xs) -> length(Xs, K) ; K = 0 ),
              K < 2,
              diag(Loc, error, dangling_door,
                   "door ~w joins ~w place(s); a door must connect two places", [Door, K], D)
            ),
            DoorDiags),
    findall(R, declared(R, room, _), Rooms),
    unreachable_room_diags(Rooms, RoomDiags),
    append(DoorDiags, RoomDiags, Diags).

allowed_either_way(A, B) :-
    declared(A, TA, _),
    declared(B, TB, _),
    (   transition(TA, TB, X), X \== nd
    ->  true
    ;   transition(TB, TA, Y), Y \== nd
    ).

%   The component with the most rooms is the house; a room outside it
%   cannot be reached. Components are found one room at a time, each
%   marking what it visits.
unreachable_room_diags(Rooms, []) :-
    length(Rooms, N), N < 2, !.
unreachable_room_diags(Rooms, Diags) :-
    foldl(room_component, Rooms, Components, []),
    foldl(bigger_component, Components, 0-[], _-Main),
    Main = [Anchor|_],
    retractall(visited(_)),
    forall(member(R, Main), assertz(visited(R))),
    findall(D,
            ( member(R, Rooms),
              \+ visited(R),
              declared(R, room, Loc),
              diag(Loc, warning, unreachable,
                   "room ~w cannot be reached from ~w, even with every door open; connect it", [R, Anchor], D)
            ),
            Diags).

% Components as lists of the rooms they hold, in order of their first room.
room_component(Room, Cs, Tail) :-
    (   visited(Room)
    ->  Cs = Tail
    ;   assertz(visited(Room)),
        dfs([Room], [Room], Nodes),
        include(is_room, Nodes, RoomsIn),
        msort(RoomsIn, Sorted),
        Cs = [Sorted|Tail]
    ).

is_room(N) :- declared(N, room, _).

dfs([], Nodes, Nodes).
dfs([N|Stack], Nodes0, Nodes) :-
    findall(M, ( adjacent(N, M), \+ visited(M) ), Next0),
    sort(Next0, Next),
    forall(member(M, Next), assertz(visited(M))),
    append(Next, Stack, Stack1),
    append(Next, Nodes0, Nodes1),
    dfs(Stack1, Nodes1, Nodes).

% The component with the most rooms; the first one found on ties.
bigger_component(Component, Best0-Main0, Best-Main) :-
    length(Component, Count),
    (   Count > Best0
    ->  Best = Count, Main = Component
    ;   Best = Best0, Main = Main0
    ).

%   Poses: every node should have a waypoint (a warning, since routing
%   works without), and a room's waypoint should lie inside its region.
pose_diags(Unique, Diags) :-
    findall(D,
            ( declared(N, _, Loc),
              \+ waypoint_at(N, _, _, _),
              diag(Loc, warning, no_waypoint,
                   "~w has no waypoint(~w, X, Y, Yaw): the robot cannot drive to it", [N, N], D)
            ),
            Missing),
    findall(D,
            ( member(fact(region(R, Polygon),_,_,_), Unique),
              declared(R, room, _),
              waypoint_at(R, X, Y, Loc),
              \+ point_in_polygon(X, Y, Polygon),
              diag(Loc, warning, waypoint_outside_region,
                   "the waypoint of ~w (~w, ~w) lies outside its region", [R, X, Y], D)
            ),
            Outside),
    append(Missing, Outside, Diags).

%   A connection's direction against its waypoints: the bearing from
%   A's waypoint to B's in the map frame (x east, y north, REP-103) more
%   than 90 degrees off the direction written means one of them is wrong.
%   Up to 90 degrees is tolerated: a door is often reached at a slant.
bearing_diags(Unique, Diags) :-
    findall(D,
            ( member(fact(connection(A, B, Dir, _), Fi, Li, Co), Unique),
              A \== B,
              waypoint_at(A, XA, YA, _),
              waypoint_at(B, XB, YB, _),
              DX is XB - XA, DY is YB - YA,
              hypot(DX, DY, Dist), Dist > 1.0e-6,
              Bearing is atan2(DY, DX),
              direction_angle(Dir, Angle),
              angle_diff(Bearing, Angle, Off), abs(Off) > pi / 2 + 1.0e-9,
              nearest_direction(Bearing, Says),
              Degrees is round(Bearing * 180 / pi),
              diag(loc(Fi, Li, Co), warning, direction_geometry,
                   "connection from ~w to ~w says ~w, but the waypoints put ~w ~w of ~w (bearing ~w\u00b0 from east, counter-clockwise); fix the direction or a waypoint",
                   [A, B, Dir, B, Says, A, Degrees], D)
            ),
            Diags).

hypot(X, Y, H) :- H is sqrt(X * X + Y * Y).

direction_angle(east, 0.0).
direction_angle(north, A) :- A is pi / 2.
direction_angle(west, A) :- A is pi.
direction_angle(south, A) :- A is -pi / 2.

% In (-pi, pi].
angle_diff(A, B, D) :-
    D0 is A - B,
    D is D0 - 2 * pi * ceiling((D0 - pi) / (2 * pi)).

nearest_direction(Bearing, Dir) :-
    aggregate_all(min(E, D),
                  ( direction_angle(D, A), angle_diff(Bearing, A, Diff), E is abs(Diff) ),
                  min(_, Dir)).

%   Even-odd rule.
point_in_polygon(X, Y, Points) :-
    Points = [First|_],
    append(Points, [First], Closed),
    crossings(Closed, X, Y, 0, N),
    N mod 2 =:= 1.

crossings([_], _, _, N, N) :- !.
crossings([point(X1, Y1), point(X2, Y2)|Rest], X, Y, N0, N) :-
    (   ( Y1 > Y, Y2 =< Y ; Y2 > Y, Y1 =< Y ),
        X < X1 + (Y - Y1) * (X2 - X1) / (Y2 - Y1)
    ->  N1 is N0 + 1
    ;   N1 = N0
    ),
    crossings([point(X2, Y2)|Rest], X, Y, N1, N).
