:- module(waypoints,
          [ route_poses/3,              % +From, +To, -Poses
            route_poses/4               % +From, +To, -Poses, +Options
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(house).
:- use_module(topology).
:- use_module(routing).

/** <module> Routes as metric poses

A route's nodes become the poses the robot drives to, from
house:waypoint/4 (metres, map frame, REP-103). Each pose faces the next
one; the last keeps its node's own yaw, so the robot arrives facing the
way a caretaker chose (into the room, say).

```
?- route_poses(kitchen, bathroom, Poses).
Poses = [pose(kitchen, -2.0, 0.0, 0.0), pose(door_one, 0.0, 0.0, 0.0), ...].
```
*/

%!  route_poses(+From, +To, -Poses) is semidet.
%!  route_poses(+From, +To, -Poses, +Options) is semidet.
%
%   Poses is a list pose(Node, X, Y, Yaw) along the minimum-cost route
%   from From to To (route/4 and its Options). Yaw (radians,
%   counter-clockwise from east) points at the next pose; the last pose
%   has its node's yaw. Fails if there is no route.
%
%   @error existence_error(waypoint, Node) if a node on the route has no
%          waypoint/4 fact.

route_poses(From, To, Poses) :-
    route_poses(From, To, Poses, []).

route_poses(From, To, Poses, Options) :-
    route(From, To, route(Path, _, _, _), Options),
    maplist(node_pose, Path, Raw),
    facing(Raw, Poses).

node_pose(Node, pose(Node, X, Y, Yaw)) :-
    (   house:waypoint(Node, X, Y, Yaw)
    ->  true
    ;   existence_error(waypoint, Node)
    ).

facing([P], [P]) :- !.
facing([pose(N, X, Y, Yaw0), pose(N2, X2, Y2, Yaw2)|Rest], [pose(N, X, Y, Yaw)|Poses]) :-
    DX is X2 - X,
    DY is Y2 - Y,
    (   DX =:= 0, DY =:= 0
    ->  Yaw = Yaw0                  % two nodes at one place: keep the first's yaw
    ;   Yaw is atan2(DY, DX)
    ),
    facing([pose(N2, X2, Y2, Yaw2)|Rest], Poses).
