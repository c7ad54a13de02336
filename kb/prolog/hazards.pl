:- module(hazards,
          [ hazard_zone/5,              % ?Id, ?Kind, ?Room, ?Shape, ?Origin
            add_observed_hazard/5,      % +Id, +Kind, +Room, +Shape, +Confidence
            check_observed_hazard/5,    % +Id, +Kind, +Room, +Shape, +Confidence
            remove_observed_hazard/1,   % +Id
            observed_hazard/5,          % ?Id, ?Kind, ?Room, ?Shape, ?Confidence
            hazard_shape/1,             % @Shape
            hazard_ttl/2,               % +Kind, -Seconds
            hazard_status/5,            % +Id, +Time, +Now, +Options, -Status
            room_at/3,                  % +X, +Y, -Room
            clear_hazards_state/0,
            hazards_state_snapshot/1,   % -Snapshot
            restore_hazards_state/1     % +Snapshot
          ]).
:- use_module(library(error)).
:- use_module(house).
:- use_module(topology).

/** <module> Hazards: marked by caretakers or observed by the robot

A hazard zone is an area the robot keeps out of and warns about. Static
hazards (a stove, stairs) are caretaker facts, house:hazard/4. Observed
hazards (a bag on the floor, a knife) come from perception through the
state store and live here until removed. Shapes are circle(X, Y, R) or
polygon([point(X, Y), ...]) in metres, map frame; perception also gives
box(Cx, Cy, Cz, Sx, Sy, Sz, Yaw) (an oriented rectangle centred on Cx, Cy,
Sx along Yaw and Sy across it, extruded over Cz +- Sz/2) and
sphere(Cx, Cy, Cz, R). See hazard_shape/1.

An observed hazard expires after a time to live (hazard_ttl/2) unless it
is seen again (perception then rewrites it with a new time); hazards a
caretaker marked never expire (hazard_status/5). The times live in the
state store, so the C++ side asks hazard_status/5 with them.

```
?- add_observed_hazard(bag1, obstacle, corridor, circle(4.0, 0.2, 0.3), 0.9),
   hazard_zone(bag1, Kind, Room, _, Origin).
Kind = obstacle, Room = corridor, Origin = observed.
```
*/

:- dynamic observed_hazard/5.

%!  observed_hazard(?Id, ?Kind, ?Room, ?Shape, ?Confidence) is nondet.
%
%   A hazard the robot observed, with the detector's Confidence in
%   [0, 1]. Written only through add_observed_hazard/5.

%!  hazard_zone(?Id, ?Kind, ?Room, ?Shape, ?Origin) is nondet.
%
%   Every hazard: Origin is `marked` for caretaker facts and `observed`
%   for the robot's.

hazard_zone(Id, Kind, Room, Shape, marked) :-
    house:hazard(Id, Kind, Room, Shape).
hazard_zone(Id, Kind, Room, Shape, observed) :-
    observed_hazard(Id, Kind, Room, Shape, _).

%!  add_observed_hazard(+Id, +Kind, +Room, +Shape, +Confidence) is det.
%
%   Record (or replace) the observed hazard Id.
%
%   @error existence_error(node, Room) if Room is not a node.
%   @error domain_error(hazard_shape, Shape) for a malformed shape.
%   @error domain_error(confidence, C) unless 0 =< C =< 1.
%   @error permission_error(modify, hazard, Id) if Id is a marked hazard.

add_observed_hazard(Id, Kind, Room, Shape, Confidence) :-
    check_observed_hazard(Id, Kind, Room, Shape, Confidence),
    transaction(( retractall(observed_hazard(Id, _, _, _, _)),
                  assertz(observed_hazard(Id, Kind, Room, Shape, Confidence)) )).

%!  check_observed_hazard(+Id, +Kind, +Room, +Shape, +Confidence) is det.
%
%   Succeeds if add_observed_hazard/5 would accept the hazard, else
%   throws its error. Changes nothing: the C++ knowledge base calls it
%   before it writes the state store.

check_observed_hazard(Id, Kind, Room, Shape, Confidence) :-
    must_be(atom, Id),
    must_be(atom, Kind),
    must_be_node(Room),
    (   hazard_shape(Shape) -> true ; domain_error(hazard_shape, Shape) ),
    must_be(number, Confidence),
    (   Confidence >= 0, Confidence =< 1 -> true ; domain_error(confidence, Confidence) ),
    (   house:hazard(Id, _, _, _)
    ->  permission_error(modify, hazard, Id)
    ;   true
    ).

%!  remove_observed_hazard(+Id) is semidet.
%
%   Forget the observed hazard Id; fails if there is none.

remove_observed_hazard(Id) :-
    must_be(atom, Id),
    retract(observed_hazard(Id, _, _, _, _)),
    !.

%!  hazard_shape(@Shape) is semidet.
%
%   Shape is a valid hazard shape: circle(X, Y, R) with R > 0,
%   polygon(Points) of at least three point(X, Y), box(Cx, Cy, Cz, Sx,
%   Sy, Sz, Yaw) with sizes > 0, or sphere(Cx, Cy, Cz, R) with R > 0;
%   metres and radians, map frame, every number finite.

hazard_shape(Shape) :-
    nonvar(Shape),
    valid_shape(Shape).

valid_shape(circle(X, Y, R)) :-
    finite_numbers([X, Y, R]), R > 0.
valid_shape(polygon(Ps)) :-
    is_list(Ps), length(Ps, N), N >= 3,
    forall(member(P, Ps), ( nonvar(P), P = point(X, Y), finite_numbers([X, Y]) )).
valid_shape(box(Cx, Cy, Cz, Sx, Sy, Sz, Yaw)) :-
    finite_numbers([Cx, Cy, Cz, Sx, Sy, Sz, Yaw]),
    Sx > 0, Sy > 0, Sz > 0.
valid_shape(sphere(Cx, Cy, Cz, R)) :-
    finite_numbers([Cx, Cy, Cz, R]), R > 0.

finite_numbers(Xs) :-
    forall(member(X, Xs), ( number(X), X =:= X, abs(X) =\= inf )).

%!  hazard_ttl(+Kind, -Seconds) is det.
%
%   How long an observed hazard of Kind stays without being seen again:
%   an `obstacle` of the OGT (bags, chairs: things that move) 900 s, a
%   semantic class from the SOD (a knife, a socket) 1800 s.

hazard_ttl(Kind, Seconds) :-
    must_be(atom, Kind),
    (   Kind == obstacle
    ->  Seconds = 900
    ;   Seconds = 1800
    ).

%!  hazard_status(+Id, +Time, +Now, +Options, -Status) is det.
%
%   Status of hazard Id last observed at Time (seconds since the epoch)
%   at Now: `marked` for a caretaker's hazard (they never expire),
%   live(SecondsLeft) or `expired` for an observed one. Options:
%   ttl(Seconds) overrides hazard_ttl/2 for every kind.
%
%   @error existence_error(hazard, Id) if Id is neither marked nor observed.
%   @error type_error(number, T) for a Time or Now that is not a number.

hazard_status(Id, _, _, _, Status) :-
    must_be(atom, Id),
    house:hazard(Id, _, _, _),
    !,
    Status = marked.
hazard_status(Id, Time, Now, Options, Status) :-
    must_be(number, Time),
    must_be(number, Now),
    must_be(list, Options),
    (   observed_hazard(Id, Kind, _, _, _)
    ->  true
    ;   existence_error(hazard, Id)
    ),
    (   memberchk(ttl(TTL), Options)
    ->  must_be(number, TTL),
        (   TTL >= 0 -> true ; domain_error(ttl, TTL) )
    ;   hazard_ttl(Kind, TTL)
    ),
    Left is Time + TTL - Now,
    (   Left > 0
    ->  Status = live(Left)
    ;   Status = expired
    ).

%!  room_at(+X, +Y, -Room) is semidet.
%
%   The room a map point (metres) belongs to: the room whose region/2
%   polygon holds it (the first in standard order if regions overlap),
%   else the room with the nearest waypoint, else the node with the
%   nearest waypoint. Fails if the house has no regions and no waypoints.

room_at(X, Y, Room) :-
    must_be(number, X),
    must_be(number, Y),
    (   setof(R, P^( house:region(R, P), inside(X, Y, P) ), [Room|_])
    ->  true
    ;   nearest(X, Y, R0, room)
    ->  Room = R0
    ;   nearest(X, Y, Room, any)
    ).

nearest(X, Y, Node, Which) :-
    aggregate_all(min(D2, N),
                  ( house:waypoint(N, WX, WY, _),
                    ( Which == room -> house:room(N) ; true ),
                    D2 is (WX - X)**2 + (WY - Y)**2 ),
                  min(_, Node)).

% Even-odd rule over the polygon's edges.
inside(X, Y, Points) :-
    last(Points, Last),
    inside_edges([Last|Points], X, Y, 0, Crossings),
    Crossings mod 2 =:= 1.

inside_edges([_], _, _, C, C) :- !.
inside_edges([point(X1, Y1), point(X2, Y2)|T], X, Y, C0, C) :-
    (   ( Y1 > Y, Y2 =< Y ; Y1 =< Y, Y2 > Y ),
        X < (X2 - X1) * (Y - Y1) / (Y2 - Y1) + X1
    ->  C1 is C0 + 1
    ;   C1 = C0
    ),
    inside_edges([point(X2, Y2)|T], X, Y, C1, C).

                 /*******************************
                 *        ROBOT-SET STATE       *
                 *******************************/

%!  clear_hazards_state is det.
%
%   Forget every observed hazard; the marked ones (facts) stay.

clear_hazards_state :-
    retractall(observed_hazard(_, _, _, _, _)).

%!  hazards_state_snapshot(-Snapshot) is det.
%
%   Snapshot holds every observed hazard, for restore_hazards_state/1.

hazards_state_snapshot(hazards(Observed)) :-
    findall(observed_hazard(I, K, R, S, C), observed_hazard(I, K, R, S, C), Observed).

%!  restore_hazards_state(+Snapshot) is det.
%
%   The observed hazards become those of Snapshot.
%
%   @error type_error(hazards_state_snapshot, S) for another term.

restore_hazards_state(Snapshot) :-
    (   nonvar(Snapshot), Snapshot = hazards(Observed)
    ->  transaction(( clear_hazards_state,
                      forall(member(C, Observed), assertz(C)) ))
    ;   type_error(hazards_state_snapshot, Snapshot)
    ).
