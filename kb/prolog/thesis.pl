:- module(thesis,
          [ goToFrom/6,                 % ?From, ?To, -Path, -Actions, -Directions, -Cost
            closeDoor/1,                % +Door
            openDoor/1                  % +Door
          ]).
:- use_module(topology).
:- use_module(routing).
:- use_module(doors).

/** <module> The thesis's motion planning predicates

The interface of the thesis's Motion Planning System (section 4.4.2,
Execution Results 4.1-4.7), kept so that its queries run unchanged.
They are thin wrappers over routing and doors: goToFrom/6 gives only
the minimum-cost route (the thesis enumerated every loop-free path on
backtracking, cheapest not necessarily first).

```
?- closeDoor(door_one), goToFrom(living_room, kitchen, P, A, D, C).
false.
```
*/

%!  goToFrom(?From, ?To, -Path, -Actions, -Directions, -Cost) is nondet.
%
%   Path, Actions, Directions and Cost describe the minimum-cost route
%   from From to To, as route/3. With From or To unbound, enumerates the
%   declared nodes in standard order and gives one route per pair that
%   has one.
%
%   @error existence_error(node, N) if From or To is bound to a non-node.

goToFrom(From, To, Path, Actions, Directions, Cost) :-
    ( var(From) -> node(From) ; true ),
    ( var(To)   -> node(To)   ; true ),
    route(From, To, route(Path, Actions, Directions, Cost)).

%!  closeDoor(+Door) is det.
%
%   Door is now closed (thesis: assert closed/1).
%
%   @error existence_error(door, Door) if Door is not a declared door.

closeDoor(Door) :-
    set_door_state(Door, closed).

%!  openDoor(+Door) is det.
%
%   Door is now open (thesis: retract closed/1).
%
%   @error existence_error(door, Door) if Door is not a declared door.

openDoor(Door) :-
    set_door_state(Door, open).
