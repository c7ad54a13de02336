:- module(actions,
          [ transition/3,               % ?FromType, ?ToType, ?Action
            step_action/3               % +From, +To, -Action
          ]).
:- use_module(topology).

/** <module> Actions between node types (thesis Table 4.1)

The transition matrix says what the robot does to move from a node of
one type to an adjacent node of another: cross the door (`cd`), follow
the corridor (`fc`), or `nd` (not defined): a step that is not allowed.

```
?- transition(room, door, A).
A = cd.
?- step_action(corridor, interior_corridor_two, A).
A = fc.
```
*/

%!  transition(?FromType, ?ToType, ?Action) is nondet.
%
%   Row FromType, column ToType of thesis Table 4.1. Action is `cd`,
%   `fc` or `nd`. The matrix is symmetric.

transition(room,     room,     cd).
transition(room,     door,     cd).
transition(room,     cross,    nd).
transition(room,     interior, fc).
transition(door,     room,     cd).
transition(door,     door,     fc).
transition(door,     cross,    fc).
transition(door,     interior, cd).
transition(cross,    room,     nd).
transition(cross,    door,     fc).
transition(cross,    cross,    fc).
transition(cross,    interior, nd).
transition(interior, room,     fc).
transition(interior, door,     cd).
transition(interior, cross,    nd).
transition(interior, interior, fc).

%!  step_action(+From, +To, -Action) is semidet.
%
%   Action is what the robot does stepping from node From to node To,
%   by their types. Fails when the step is `nd` (not allowed) or when
%   either node has no type. Adjacency and door states are not checked.

step_action(From, To, Action) :-
    node_type(From, FromType),
    node_type(To, ToType),
    !,
    transition(FromType, ToType, Action),
    Action \== nd.
