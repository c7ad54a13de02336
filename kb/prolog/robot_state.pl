:- module(robot_state,
          [ robot_state_module/4,       % ?Module, ?Clear, ?Snapshot, ?Restore
            clear_robot_state/0,
            robot_state_snapshot/1,     % -Snapshot
            restore_robot_state/1       % +Snapshot
          ]).
:- use_module(library(error)).
:- use_module(library(apply)).
:- use_module(doors).
:- use_module(hazards).
:- use_module(people).
:- use_module(objects).

/** <module> The robot-set state, listed once

What the robot learns while it runs (door states, observed hazards,
sightings and enrolled people, the object map), as opposed to the house
facts the caretaker writes. The state store keeps it durably; the
engine holds it in the dynamic predicates of the modules listed by
robot_state_module/4. The C++ knowledge base clears it before it
replays the store, the house tests save, clear and restore it around
each test, and the plunit helpers clear it: all through this list, so
that a new kind of robot-set state is handled everywhere once it is
listed here (robot_state.plt fails for a dynamic predicate of a listed
module that the module's snapshot misses).

```
?- robot_state_snapshot(S), clear_robot_state, restore_robot_state(S).
```
*/

%!  robot_state_module(?Module, ?Clear, ?Snapshot, ?Restore) is nondet.
%
%   Module holds robot-set state; Module:Clear/0 forgets it,
%   Module:Snapshot/1 gives a term holding it and Module:Restore/1 puts
%   such a term back (after clearing).

robot_state_module(doors,   clear_doors_state,   doors_state_snapshot,   restore_doors_state).
robot_state_module(hazards, clear_hazards_state, hazards_state_snapshot, restore_hazards_state).
robot_state_module(people,  clear_people_state,  people_state_snapshot,  restore_people_state).
robot_state_module(objects, clear_objects_state, objects_state_snapshot, restore_objects_state).

%!  clear_robot_state is det.
%
%   Forget all robot-set state: the house is as its facts say.

clear_robot_state :-
    forall(robot_state_module(M, Clear, _, _), call(M:Clear)).

%!  robot_state_snapshot(-Snapshot) is det.
%
%   Snapshot is all robot-set state, a list Module-ModuleSnapshot, for
%   restore_robot_state/1.

robot_state_snapshot(Snapshot) :-
    findall(M-S, ( robot_state_module(M, _, Save, _), call(M:Save, S) ), Snapshot).

%!  restore_robot_state(+Snapshot) is det.
%
%   All robot-set state becomes that of Snapshot, from
%   robot_state_snapshot/1; a module Snapshot does not name is cleared.
%
%   @error type_error(robot_state_snapshot, S) unless S is such a list.
%   @error existence_error(robot_state_module, M) for a module not listed.

restore_robot_state(Snapshot) :-
    (   is_list(Snapshot), maplist([E]>>(nonvar(E), E = _-_), Snapshot)
    ->  true
    ;   type_error(robot_state_snapshot, Snapshot)
    ),
    forall(member(M-_, Snapshot),
           (   robot_state_module(M, _, _, _) -> true ; existence_error(robot_state_module, M) )),
    transaction(( clear_robot_state,
                  forall(member(M-S, Snapshot),
                         ( robot_state_module(M, _, _, Restore), call(M:Restore, S) )) )).
