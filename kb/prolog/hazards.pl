:- module(hazards,
          [ hazard_zone/5,              % ?Id, ?Kind, ?Room, ?Shape, ?Origin
            add_observed_hazard/5,      % +Id, +Kind, +Room, +Shape, +Confidence
            check_observed_hazard/5,    % +Id, +Kind, +Room, +Shape, +Confidence
            remove_observed_hazard/1,   % +Id
            observed_hazard/5           % ?Id, ?Kind, ?Room, ?Shape, ?Confidence
          ]).
:- use_module(library(error)).
:- use_module(house).
:- use_module(topology).

/** <module> Hazards: marked by caretakers or observed by the robot

A hazard zone is an area the robot keeps out of and warns about. Static
hazards (a stove, stairs) are caretaker facts, house:hazard/4. Observed
hazards (a bag on the floor, a knife) come from perception through the
state store and live here until removed. Shapes are circle(X, Y, R) or
polygon([point(X, Y), ...]) in metres, map frame.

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
    (   valid_shape(Shape) -> true ; domain_error(hazard_shape, Shape) ),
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

valid_shape(circle(X, Y, R)) :-
    number(X), number(Y), number(R), R > 0.
valid_shape(polygon(Ps)) :-
    is_list(Ps), length(Ps, N), N >= 3,
    forall(member(P, Ps), ( P = point(X, Y), number(X), number(Y) )).
