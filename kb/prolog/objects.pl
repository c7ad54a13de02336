:- module(objects,
          [ object/4,                   % ?Id, ?Label, ?Room, ?Box
            check_object/4,             % +Id, +Label, +Room, +Box
            replace_objects/1,          % +Objects
            objects_in/2,               % +Room, -Ids
            clear_objects_state/0,
            objects_state_snapshot/1,   % -Snapshot
            restore_objects_state/1     % +Snapshot
          ]).
:- use_module(library(error)).
:- use_module(library(apply)).
:- use_module(topology).

/** <module> The semantic object map: what the robot has seen where

Objects come from perception (`hestia perceive objects`, the thesis's
semantic object map, section 4.2.4) through the state store: a label's
instance, the room it is in, and its axis-aligned box in the map frame,
metres. The map is replaced as a whole each time it is rebuilt.

```
?- object(Id, microwave, Room, _).
Id = microwave_1, Room = kitchen.
```
*/

:- dynamic object/4.

%!  object(?Id, ?Label, ?Room, ?Box) is nondet.
%
%   Object Id is an instance of Label in Room (`unknown` when its centre
%   is in no room's region), inside Box = aabb(MinX, MinY, MinZ, MaxX,
%   MaxY, MaxZ). Written only through replace_objects/1.

%!  check_object(+Id, +Label, +Room, +Box) is det.
%
%   Succeeds if replace_objects/1 would accept the object, else throws.
%
%   @error existence_error(node, Room) for a room that is not a node
%   (other than `unknown`).
%   @error domain_error(object_box, Box) unless Box is aabb/6 of finite
%   numbers with each minimum at most its maximum.

check_object(Id, Label, Room, Box) :-
    must_be(atom, Id),
    must_be(atom, Label),
    must_be(atom, Room),
    (   Room == unknown -> true ; must_be_node(Room) ),
    (   valid_box(Box) -> true ; domain_error(object_box, Box) ).

valid_box(Box) :-
    nonvar(Box),
    Box = aabb(X0, Y0, Z0, X1, Y1, Z1),
    maplist(finite, [X0, Y0, Z0, X1, Y1, Z1]),
    X0 =< X1, Y0 =< Y1, Z0 =< Z1.

finite(X) :- number(X), X =:= X, abs(X) =\= inf.

%!  replace_objects(+Objects) is det.
%
%   Objects, a list of object(Id, Label, Room, Box), becomes the object
%   map, in one transaction; each is checked first (check_object/4), and
%   on an error the map is unchanged.

replace_objects(Objects) :-
    must_be(list, Objects),
    forall(member(O, Objects),
           ( O = object(Id, Label, Room, Box) -> check_object(Id, Label, Room, Box)
           ; type_error(object, O) )),
    transaction(( retractall(object(_, _, _, _)),
                  forall(member(O, Objects), assertz(O)) )).

%!  objects_in(+Room, -Ids) is det.
%
%   Ids are the objects seen in Room, sorted.

objects_in(Room, Ids) :-
    must_be(atom, Room),
    findall(Id, object(Id, _, Room, _), Ids0),
    sort(Ids0, Ids).

                 /*******************************
                 *        ROBOT-SET STATE       *
                 *******************************/

%!  clear_objects_state is det.
%
%   Forget the object map.

clear_objects_state :-
    retractall(object(_, _, _, _)).

%!  objects_state_snapshot(-Snapshot) is det.
%
%   Snapshot holds the object map, for restore_objects_state/1.

objects_state_snapshot(objects(Objects)) :-
    findall(object(I, L, R, B), object(I, L, R, B), Objects).

%!  restore_objects_state(+Snapshot) is det.
%
%   The object map becomes that of Snapshot (unchecked: it was checked
%   when it was made).
%
%   @error type_error(objects_state_snapshot, S) for another term.

restore_objects_state(Snapshot) :-
    (   nonvar(Snapshot), Snapshot = objects(Objects)
    ->  transaction(( clear_objects_state,
                      forall(member(O, Objects), assertz(O)) ))
    ;   type_error(objects_state_snapshot, Snapshot)
    ).
