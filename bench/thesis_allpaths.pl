:- module(thesis_allpaths,
          [ allpaths_shortest/7,        % +From, +To, -Path, -Actions, -Directions, -Cost, -NPaths
            allpaths_within/4           % +From, +To, +Seconds, -Result
          ]).
:- use_module(library(lists)).
:- use_module(library(time)).

/** <module> The thesis's all-paths route search, for benchmarking only

A reproduction of the Motion Planning System of the thesis (Cruz et al.,
Universidad de Alicante 2021, section 4.4.2): the connection rules of
Source Code 4.1 and the action rules of Source Code 4.2, as printed,
over the house facts of module `house`, and the path search the text
describes: recursively follow direct connections until the goal is
reached, never repeating a node, and collect every such path; the route
is the one of minimum cost among all of them. The work is the number of
loop-free paths, which grows exponentially with the house.

This is the baseline Hestia's routing (Dijkstra in C++) replaces; it is
not part of the knowledge base. Consult it into an engine that has the
rule modules loaded (module `house` must exist). The exports have names
of their own because consulting imports them into `user`, where the
kb's thesis module already put goToFrom/6; call goToFrom/6 of this
module qualified, thesis_allpaths:goToFrom/6.

```
?- allpaths_shortest(kitchen, bedroom, P, A, D, C, N).
P = [kitchen, door_one, interior_corridor_one, corridor,
     interior_corridor_two, interior_corridor_three, door_four, bedroom],
A = [cd, cd, fc, fc, fc, cd, cd],
D = [east, east, east, east, east, south, south],
C = 700, N = 1.
```
*/

:- import(house:room/1).
:- import(house:door/1).
:- import(house:interior/1).
:- import(house:cross/1).
:- import(house:connection/4).
:- import(house:closed/1).

% --- Source Code 4.1: connection rules -----------------------------------

%Directions
dir(north).
dir(south).
dir(east).
dir(west).

%Reversibility of orientations
revDir(east,west).
revDir(north,south).

%Revert orientations
isRevDir(X,Y) :- revDir(X,Y).
isRevDir(X,Y) :- revDir(Y,X).

% Look for direct connections
hasConnection(X,X, none, 0).
hasConnection(X,Y,Direction,Cost) :- dir(Direction),
    connection(X,Y,Direction,Cost).
hasConnection(X,Y,Direction,Cost) :- dir(Direction),
    isRevDir(Direction,Reversed),
    connection(Y,X,Reversed,Cost).

% --- Source Code 4.2: action rules ---------------------------------------

%Action definition
action(X,X, none) :- isPlace(X).
action(X,Y, cd) :- room(X), room(Y), X\=Y.
action(X,Y, fc) :- cross(X), cross(Y), X\=Y.
action(X,Y, fc) :- door(X), door(Y), X\=Y.
action(X,Y, fc) :- interior(X), interior(Y), X\=Y.
action(X,Y, cd) :- room(X), door(Y), not(closed(Y)), X\=Y.
action(X,Y, fc) :- room(X), interior(Y), X\=Y.
action(X,Y, fc) :- cross(X), door(Y), X\=Y.
action(X,Y, cd) :- door(X), not(closed(X)), interior(Y), X\=Y.

%Know if X is an existing place
isPlace(X) :- room(X).
isPlace(X) :- door(X).
isPlace(X) :- interior(X).
isPlace(X) :- cross(X).

%Action rules than ensures reversibility
isAction(X,X,Action) :- action(X,X,Action).
isAction(X,Y,Action) :- action(X,Y,Action), X\=Y, !.
isAction(X,Y,Action) :- action(Y,X,Action), X\=Y, !.

% --- Section 4.4.2: loop-free path search --------------------------------

%!  goToFrom(?From, ?To, -Path, -Actions, -Directions, -Cost) is nondet.
%
%   On backtracking, every loop-free path from From to To (cheapest not
%   necessarily first), as the thesis's goToFrom/6.

goToFrom(From, To, Path, Actions, Directions, Cost) :-
    isPlace(From),
    isPlace(To),
    path(From, To, [From], RevPath, Actions, Directions, Cost),
    reverse(RevPath, Path).

% path(+Node, +To, +Visited, -Path, -Actions, -Directions, -Cost): the
% search stops at To; a node already on the path is never entered again.
path(Node, To, Visited, Visited, [], [], 0) :-
    Node == To,
    !.
path(Node, To, Visited, Path, [Action|Actions], [Dir|Dirs], Cost) :-
    hasConnection(Node, Next, Dir, StepCost),
    \+ memberchk(Next, Visited),
    isAction(Node, Next, Action),
    path(Next, To, [Next|Visited], Path, Actions, Dirs, RestCost),
    Cost is StepCost + RestCost.

%!  allpaths_shortest(+From, +To, -Path, -Actions, -Directions, -Cost, -NPaths) is semidet.
%
%   All loop-free paths are collected with findall/3 and the cheapest
%   (the first found among equals) is kept. NPaths is how many there
%   were. Fails if there is none.

allpaths_shortest(From, To, Path, Actions, Directions, Cost, NPaths) :-
    findall(C-r(P, A, D), goToFrom(From, To, P, A, D, C), All),
    All \== [],
    length(All, NPaths),
    keysort(All, [Cost-r(Path, Actions, Directions)|_]).

%!  allpaths_within(+From, +To, +Seconds, -Result) is det.
%
%   Result is route(Path, Actions, Directions, Cost, NPaths), `none` if
%   there is no path, or `timeout` if the search did not finish within
%   Seconds (wall clock).

allpaths_within(From, To, Seconds, Result) :-
    catch(call_with_time_limit(Seconds,
                               (   allpaths_shortest(From, To, P, A, D, C, N)
                               ->  Result0 = route(P, A, D, C, N)
                               ;   Result0 = none
                               )),
          E,
          (   time_limit_error(E)
          ->  Result0 = timeout
          ;   throw(E)
          )),
    Result = Result0.

time_limit_error(time_limit_exceeded).
time_limit_error(time_limit_exceeded(_)).
