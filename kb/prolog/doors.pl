:- module(doors,
          [ door_state/2,               % ?Door, ?State
            set_door_state/2,           % +Door, +State
            door_state_value/1,         % ?State
            non_open_doors/1            % -Pairs
          ]).
:- use_module(library(error)).
:- use_module(house).
:- use_module(topology).

/** <module> Door states

A door is `open`, `closed` or `unknown`. A door's state is, in order:
what the robot last set (set_door_state/2), else `closed` when the house
facts say closed/1, else `open` (the thesis's default: a door nobody
closed can be passed).

```
?- set_door_state(door_one, closed), door_state(door_one, S).
S = closed.
```
*/

:- dynamic state/2.                     % state(Door, State), robot-set

%!  door_state_value(?State) is nondet.
%
%   State is one of the door states: open, closed, unknown.

door_state_value(open).
door_state_value(closed).
door_state_value(unknown).

%!  door_state(?Door, ?State) is nondet.
%
%   Door is in State. With Door unbound, every declared door is given
%   once, in standard order.
%
%   @error existence_error(door, Door) if Door is bound and not a door.

door_state(Door, State) :-
    nonvar(Door),
    !,
    must_be_door(Door),
    effective_state(Door, State0),
    State = State0.
door_state(Door, State) :-
    setof(D, house:door(D), Doors),
    member(Door, Doors),
    effective_state(Door, State).

effective_state(Door, State) :-
    (   state(Door, S)
    ->  State = S
    ;   house:closed(Door)
    ->  State = closed
    ;   State = open
    ).

%!  set_door_state(+Door, +State) is det.
%
%   Record that Door is now in State. Routing sees the change at its
%   next query.
%
%   @error existence_error(door, Door) if Door is not a declared door.
%   @error domain_error(door_state, State) unless State is open, closed
%          or unknown.

set_door_state(Door, State) :-
    must_be_door(Door),
    must_be(atom, State),
    (   door_state_value(State)
    ->  true
    ;   domain_error(door_state, State)
    ),
    transaction(( retractall(state(Door, _)),
                  assertz(state(Door, State)) )).

%!  non_open_doors(-Pairs) is det.
%
%   Pairs is a list Door-State of every door whose state is not `open`,
%   in no particular order. Cheap when few doors are closed: it does not
%   visit open doors.

non_open_doors(Pairs) :-
    findall(D-S, ( state(D, S), S \== open ), Robot),
    findall(D-closed, ( house:closed(D), \+ state(D, _) ), Initial),
    append(Robot, Initial, Pairs).
