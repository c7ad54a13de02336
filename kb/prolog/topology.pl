:- module(topology,
          [ node/1,                     % ?Node
            node_type/2,                % ?Node, ?Type
            node_type_name/1,           % ?Type
            direction/1,                % ?Direction
            reverse_direction/2,        % ?Direction, ?Reversed
            edge/4,                     % ?From, ?To, ?Direction, ?Cost
            must_be_node/1,             % @Node
            must_be_door/1,             % @Door
            closest_nodes/3,            % +Name, +Max, -Nodes
            closest_names/4             % +Name, +Known, +Max, -Closest
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).
:- use_module(house).

/** <module> House topology: node types, directions and edges

The graph of the thesis (section 4.4.2): nodes are rooms, doors,
interior junctions and cross junctions; each connection/4 fact is
written once and is usable both ways with its direction reversed.

```
?- edge(door_one, kitchen, Dir, Cost).
Dir = west, Cost = 100.
```
*/

%!  node_type_name(?Type) is nondet.
%
%   Type is one of the four node types of thesis Table 4.1, in the order
%   in which node_type/2 tries them.

node_type_name(room).
node_type_name(door).
node_type_name(interior).
node_type_name(cross).

%!  node_type(?Node, ?Type) is nondet.
%
%   Node is declared with Type. A node declared with two types (an error
%   the facts checker reports) yields both.

node_type(Node, room)     :- house:room(Node).
node_type(Node, door)     :- house:door(Node).
node_type(Node, interior) :- house:interior(Node).
node_type(Node, cross)    :- house:cross(Node).

%!  node(?Node) is nondet.
%
%   Node is a declared node. When Node is unbound, each node is given
%   once, in standard order.

node(Node) :-
    nonvar(Node),
    !,
    once(node_type(Node, _)).
node(Node) :-
    setof(N, T^node_type(N, T), Nodes),
    member(Node, Nodes).

%!  direction(?Direction) is nondet.
%
%   The four headings of the thesis (Source Code 4.1 `dir/1`).

direction(north).
direction(south).
direction(east).
direction(west).

%!  reverse_direction(?Direction, ?Reversed) is nondet.
%
%   Reversed is the heading opposite to Direction (thesis `isRevDir/2`).

reverse_direction(north, south).
reverse_direction(south, north).
reverse_direction(east, west).
reverse_direction(west, east).

%!  edge(?From, ?To, ?Direction, ?Cost) is nondet.
%
%   There is a connection between From and To, heading Direction, in
%   either of the two ways it may be written (thesis `hasConnection/4`,
%   without its zero-cost self loop). Door states are not considered.

edge(From, To, Direction, Cost) :-
    house:connection(From, To, Direction, Cost).
edge(From, To, Direction, Cost) :-
    house:connection(To, From, Reversed, Cost),
    reverse_direction(Reversed, Direction).

%!  must_be_node(@Node) is det.
%
%   @error instantiation_error if Node is unbound.
%   @error type_error(atom, Node) if Node is not an atom.
%   @error existence_error(node, Node) if Node is not declared. The
%          error's context message suggests the closest known names.

must_be_node(Node) :-
    must_be(atom, Node),
    (   node(Node)
    ->  true
    ;   unknown_name_error(node, Node)
    ).

%!  must_be_door(@Door) is det.
%
%   As must_be_node/1, for a node declared with door/1.
%
%   @error existence_error(door, Door) if Door is not a declared door.

must_be_door(Door) :-
    must_be(atom, Door),
    (   house:door(Door)
    ->  true
    ;   unknown_name_error(door, Door)
    ).

unknown_name_error(Kind, Name) :-
    (   Kind == door
    ->  findall(D, house:door(D), Known)
    ;   findall(N, node(N), Known)
    ),
    closest_names(Name, Known, 3, Closest),
    suggestion_message(Closest, Message),
    throw(error(existence_error(Kind, Name), context(_, Message))).

suggestion_message([], "no similar name is declared").
suggestion_message([N|Ns], Message) :-
    atomic_list_concat([N|Ns], ', ', Text),
    format(string(Message), "did you mean ~w?", [Text]).

%!  closest_nodes(+Name, +Max, -Nodes) is det.
%
%   Nodes are at most Max declared nodes whose names are closest to Name
%   by edit distance, closest first, ties in standard order. Only names
%   within a distance of max(2, length/3) are proposed, so that a wild
%   guess gets no suggestion.

closest_nodes(Name, Max, Nodes) :-
    must_be(atomic, Name),
    must_be(nonneg, Max),
    findall(N, node(N), Known),
    closest_names(Name, Known, Max, Nodes).

%!  closest_names(+Name, +Known, +Max, -Closest) is det.
%
%   As closest_nodes/3, among the names in the list Known.

closest_names(Name, Known, Max, Closest) :-
    atom_codes(Name, Codes),
    length(Codes, Len),
    Limit is max(2, Len // 3),
    findall(D-K,
            ( member(K, Known),
              atom_codes(K, KCodes),
              length(KCodes, KLen),
              abs(KLen - Len) =< Limit,
              edit_distance(Codes, KCodes, D),
              D =< Limit
            ),
            Scored),
    keysort(Scored, Sorted),
    pairs_values(Sorted, Ordered),
    length(Ordered, Count),
    Take is min(Max, Count),
    length(Closest, Take),
    append(Closest, _, Ordered).

% Levenshtein distance, one row at a time.
edit_distance(As, Bs, D) :-
    length(Bs, N),
    numlist(0, N, Row0),
    foldl(edit_row(Bs), As, Row0-0, Row-_),
    last(Row, D).

edit_row(Bs, A, Prev-I0, Row-I) :-
    I is I0 + 1,
    Prev = [P0|Ps],
    edit_cells(Bs, A, P0, Ps, I, Cells),
    Row = [I|Cells].

edit_cells([], _, _, [], _, []).
edit_cells([B|Bs], A, Diag, [Up|Ups], Left, [C|Cs]) :-
    (   A == B -> Sub = Diag ; Sub is Diag + 1 ),
    C is min(Sub, min(Up + 1, Left + 1)),
    edit_cells(Bs, A, Up, Ups, C, Cs).
