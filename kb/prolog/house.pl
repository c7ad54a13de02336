:- module(house,
          [ room/1,                     % ?Room
            door/1,                     % ?Door
            interior/1,                 % ?Node
            cross/1,                    % ?Node
            connection/4,               % ?From, ?To, ?Direction, ?Cost
            closed/1,                   % ?Door
            fact_schema/2               % ?Head, ?Doc
          ]).

/** <module> The facts a caretaker writes about a house

This module only holds data. It is filled by facts:load_house/2, which
reads caretaker files as terms and never executes them; nothing else
should assert here. The schema below is the single list of what a facts
file may contain, so the loader, the checker and the docs agree.

```
?- facts:load_house(['facts/thesis_house.pl'], Diagnostics),
   house:connection(kitchen, To, Dir, Cost).
To = door_one, Dir = east, Cost = 100.
```
*/

:- dynamic
    room/1,
    door/1,
    interior/1,
    cross/1,
    connection/4,
    closed/1.

%!  room(?Room) is nondet.
%   Room is a tagged room (thesis Table 4.1 node type `room`).
%!  door(?Door) is nondet.
%   Door is a doorway node; its state is kept by the doors module.
%!  interior(?Node) is nondet.
%   Node is a junction inside a tagged room (type `interior`).
%!  cross(?Node) is nondet.
%   Node is a junction outside any tagged room (type `cross`).
%!  connection(?From, ?To, ?Direction, ?Cost) is nondet.
%   A traversable edge, written once. Direction (north, south, east or
%   west) is the heading from From to To; the reverse edge is implied.
%   Cost is a positive number in the house's own unit.
%!  closed(?Door) is nondet.
%   Door is closed when the facts are loaded (thesis `closed/1`). The
%   robot's later observations, kept by the doors module, override it.

%!  fact_schema(?Head, ?Doc) is nondet.
%
%   Head is a fact a caretaker may write, with each argument replaced by
%   its type: `node` (an atom naming a node), `direction` (north, south,
%   east or west) or `cost` (a number > 0). Doc says what it means.

fact_schema(room(node),       "a room").
fact_schema(door(node),       "a door").
fact_schema(interior(node),   "a junction inside a room").
fact_schema(cross(node),      "a junction outside any room").
fact_schema(connection(node, node, direction, cost),
            "an edge, written once, usable both ways").
fact_schema(closed(node),     "a door that is closed at start").
