:- module(doors,
          [ door_state/2,               % ?Door, ?State
            door_state/4,               % ?Door, ?State, ?Source, ?Time
            set_door_state/2,           % +Door, +State
            set_door_state/4,           % +Door, +State, +Source, +Time
            door_state_value/1,         % ?State
            check_door_state/2,         % +Door, +State
            non_open_doors/1,           % -Pairs
            clear_doors_state/0,
            doors_state_snapshot/1,     % -Snapshot
            restore_doors_state/1       % +Snapshot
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
:- dynamic state_since/3.               % state_since(Door, Source, Time)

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

%!  door_state(?Door, ?State, ?Source, ?Time) is nondet.
%
%   As door_state/2, with who set the state (Source, e.g. `cli` or
%   `perception`) and when (Time, seconds since the Unix epoch). A state
%   that comes from the facts has Source `facts` and Time 0; a door
%   nobody set has Source `default` and Time 0.

door_state(Door, State, Source, Time) :-
    door_state(Door, State),
    (   state_since(Door, S, T)
    ->  Source = S, Time = T
    ;   house:closed(Door), \+ state(Door, _)
    ->  Source = facts, Time = 0
    ;   Source = default, Time = 0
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
    get_time(Now),
    set_door_state(Door, State, prolog, Now).

%!  set_door_state(+Door, +State, +Source, +Time) is det.
%
%   As set_door_state/2, recording who set it and when. This is what
%   the C++ knowledge base calls after the state store has committed.

set_door_state(Door, State, Source, Time) :-
    check_door_state(Door, State),
    must_be(atom, Source),
    must_be(number, Time),
    transaction(( retractall(state(Door, _)),
                  retractall(state_since(Door, _, _)),
                  assertz(state(Door, State)),
                  assertz(state_since(Door, Source, Time)) )).

%!  check_door_state(+Door, +State) is det.
%
%   Succeeds if Door may be set to State, else throws the error
%   set_door_state/2 would. Changes nothing.

check_door_state(Door, State) :-
    must_be_door(Door),
    must_be(atom, State),
    (   door_state_value(State)
    ->  true
    ;   domain_error(door_state, State)
    ).

%!  non_open_doors(-Pairs) is det.
%
%   Pairs is a list Door-State of every door whose state is not `open`,
%   in no particular order. Cheap when few doors are closed: it does not
%   visit open doors.

non_open_doors(Pairs) :-
    findall(D-S, ( state(D, S), S \== open ), Robot),
    findall(D-closed, ( house:closed(D), \+ state(D, _) ), Initial),
    append(Robot, Initial, Pairs).

                 /*******************************
                 *        ROBOT-SET STATE       *
                 *******************************/

% What the robot set, as robot_state.pl lists it: cleared when a
% knowledge base starts, saved and restored around each house test.

%!  clear_doors_state is det.
%
%   Forget every door state the robot set; doors are as the facts say.

clear_doors_state :-
    transaction(( retractall(state(_, _)),
                  retractall(state_since(_, _, _)) )).

%!  doors_state_snapshot(-Snapshot) is det.
%
%   Snapshot holds every door state the robot set, for
%   restore_doors_state/1.

doors_state_snapshot(doors(States, Since)) :-
    findall(state(D, S), state(D, S), States),
    findall(state_since(D, Src, T), state_since(D, Src, T), Since).

%!  restore_doors_state(+Snapshot) is det.
%
%   The robot-set door states become those of Snapshot, from
%   doors_state_snapshot/1.
%
%   @error type_error(doors_state_snapshot, S) for another term.

restore_doors_state(Snapshot) :-
    (   nonvar(Snapshot), Snapshot = doors(States, Since)
    ->  transaction(( clear_doors_state,
                      forall(member(C, States), assertz(C)),
                      forall(member(C, Since), assertz(C)) ))
    ;   type_error(doors_state_snapshot, Snapshot)
    ).
