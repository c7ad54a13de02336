:- module(routing,
          [ route/3,                    % +From, +To, -Route
            route/4,                    % +From, +To, -Route, +Options
            route_blockers/3,           % +From, +To, -Doors
            route_blockers/4,           % +From, +To, -Doors, +Options
            route_hazard_blockers/3,    % +From, +To, -Hazards
            route_hazard_blockers/4,    % +From, +To, -Hazards, +Options
            reachable/2,                % +From, -Nodes
            reachable/3,                % +From, -Nodes, +Options
            default_unknown_door_penalty/1 % -Penalty
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(option)).
:- use_module(library(pairs)).
:- use_module(house).
:- use_module(topology).
:- use_module(actions).
:- use_module(doors).
:- use_module(hazards).

/** <module> Minimum-cost routes between house nodes

The thesis (section 4.4.2) enumerated every loop-free path and kept the
cheapest, which is exponential in the size of the house. Here the
search is Dijkstra's, run in C++ (foreign predicates of module
`hestia_graph`, registered by the embedding program) over a graph that
is rebuilt only when the topology facts change: a door changing state
only updates the door table. Staleness is detected with the database
generation of each fact predicate, so any change to the facts, however
it was made, is seen by the next query.

A step from node A to node B is allowed when there is an edge between
them, the Table 4.1 action for their types is not `nd`, and neither of
them is a closed door. An `unknown` door may be passed by default at a
cost penalty per door; the option unknown_doors(forbid) treats it as
closed.

Observed hazards (hazards:observed_hazard/5) are part of the route, as
hazards:hazard_response/3 says for their kind: a hazard to `avoid` keeps
the route out of its node, one to pass(Penalty) costs Penalty more at
its node, so the search weighs it against a detour. A hazard to avoid
where the route starts is passed at penalty 0: the robot is there
already, and the route leads out. Hazards a caretaker marked
(house:hazard/4) are fixed features the metric planner keeps out of, not
the route's concern. The option penalties(-List) gives the cost's
breakdown. Every command that routes (`hestia route`, `run`, `plan`, the
console) asks route/4, so all of them apply this one policy.

Ties between routes of equal cost are broken deterministically: fewer
steps first; among routes with the same cost and step count, each node
is reached from the predecessor whose name is first in standard order.
The answer therefore does not depend on the order in which facts were
written.

```
?- route(kitchen, bathroom, route(Path, Actions, Directions, Cost)).
Path = [kitchen, door_one, interior_corridor_one, door_three, bathroom],
Actions = [cd, cd, cd, cd],
Directions = [east, east, south, south],
Cost = 400.
```
*/

%!  default_unknown_door_penalty(-Penalty) is det.
%
%   The cost added for each `unknown` door a route passes through,
%   unless the option unknown_door_penalty(P) says otherwise. It is one
%   thesis edge (100), so a known-open detour of up to one extra edge is
%   preferred to an unknown door.

default_unknown_door_penalty(100).

%!  route(+From, +To, -Route) is semidet.
%!  route(+From, +To, -Route, +Options) is semidet.
%
%   Route is the minimum-cost route from node From to node To, a term
%   route(Path, Actions, Directions, Cost): Path lists the nodes from
%   From to To, Actions and Directions have one element per step
%   (Table 4.1 action and heading), Cost is the sum of the edge costs
%   plus penalties (unknown doors, observed hazards passed). Fails if
%   there is no route. Options:
%
%     - unknown_doors(+Policy)
%       `allow` (default) routes through doors in state `unknown` at a
%       penalty; `forbid` treats them as closed.
%     - unknown_door_penalty(+Cost)
%       The penalty per unknown door (default: see
%       default_unknown_door_penalty/1).
%     - closed(+Doors)
%       Treat these doors as closed for this query only.
%     - open(+Doors)
%       Treat these doors as open for this query only (closed/1 wins
%       for a door in both lists).
%     - avoid(+Nodes)
%       Never pass through these nodes (rooms, doors, junctions), e.g. a
%       room with a hazard to keep out of. From and To are never
%       avoided: the route starts and ends where it was asked to.
%     - hazards(+Policy)
%       `observe` (default) applies the observed hazards as the module
%       header says; `ignore` routes as if there were none.
%     - hazard_policies(+Policies)
%       hazard_policy(Kind, Response) terms that override
%       hazards:hazard_response/3's defaults (a task script's).
%     - penalties(-Penalties)
%       Unified with the parts of Cost that are not distance, in path
%       order: unknown_door(Door, Cost) and hazard(Id, Kind, Node, Cost)
%       ([] when there are none).
%     - distance(-Distance)
%       Unified with Cost less the penalties: the edge costs alone.
%
%   A To that holds a hazard to avoid has no route (unless it is From).
%
%   @error existence_error(node, N) if From or To is not a node.
%   @error existence_error(door, D) if an option names a non-door.
%   @error domain_error(route_option, O) for an unknown option.
%   @error domain_error(unknown_doors_policy, P) unless P is allow or
%          forbid.
%   @error domain_error(hazards_policy, P) unless P is observe or ignore.
%   @error domain_error(hazard_policy, P) for a malformed
%          hazard_policies/1 element.

route(From, To, Route) :-
    route(From, To, Route, []).

route(From, To, route(Path, Actions, Directions, Cost), Options) :-
    must_be_node(From),
    must_be_node(To),
    route_options(Options, From, Opts, Hazards),
    \+ avoided_end(To, From, Hazards),
    sync_graph,
    hestia_graph:'$route'(From, To, Opts, Path, Actions, Directions, Cost,
                          breakdown(Distance, Raw)),
    maplist(penalty_term(Hazards), Raw, Penalties),
    output_option(penalties(Penalties), Options),
    output_option(distance(Distance), Options).

%   The C++ search tags a hazard's node cost with the hazard's id.
penalty_term(Hazards, Raw, Penalty) :-
    penalty_term_(Raw, Hazards, Penalty).

penalty_term_(unknown_door(Door, Cost), _, unknown_door(Door, Cost)).
penalty_term_(node_cost(Node, Id, Cost), Hazards, hazard(Id, Kind, Node, Cost)) :-
    memberchk(h(Id, Kind, Node, _), Hazards).

output_option(Option, Options) :-
    (   memberchk(Option, Options)
    ->  true
    ;   functor(Option, Name, 1),
        functor(Template, Name, 1),
        \+ memberchk(Template, Options)
    ).

%   To holds a hazard to avoid, and the route does not start there.
avoided_end(To, From, Hazards) :-
    To \== From,
    memberchk(h(_, _, To, avoid), Hazards).

%!  route_hazard_blockers(+From, +To, -Hazards) is semidet.
%!  route_hazard_blockers(+From, +To, -Hazards, +Options) is semidet.
%
%   There is no route from From to To only because of hazards to avoid:
%   Hazards are the ids (sorted) of those on the route there would be if
%   hazards were ignored (To's own included). Fails if there is a route,
%   or if there would be none without hazards either. Options as route/4.

route_hazard_blockers(From, To, Ids) :-
    route_hazard_blockers(From, To, Ids, []).

route_hazard_blockers(From, To, Ids, Options) :-
    \+ route(From, To, _, Options),
    route(From, To, route(Path, _, _, _), [hazards(ignore)|Options]),
    route_options(Options, From, _, Hazards),
    findall(Id, ( member(h(Id, _, Node, avoid), Hazards),
                  Node \== From,
                  memberchk(Node, Path) ),
            Ids0),
    sort(Ids0, Ids),
    Ids \== [].

%!  route_blockers(+From, +To, -Doors) is nondet.
%!  route_blockers(+From, +To, -Doors, +Options) is nondet.
%
%   Doors is a set (sorted list) of blocking doors whose opening would
%   give a route from From to To. Blocking doors are the closed ones,
%   and the unknown ones under unknown_doors(forbid). The first answer
%   is a smallest such set (ties: the one giving the cheapest route);
%   on backtracking come alternatives that avoid one door of it, by
%   increasing size, none a superset of an earlier answer. If a route
%   exists, the only answer is []. Fails if From and To are not
%   connected even with every door open, hazards to avoid kept out of
%   (see route_hazard_blockers/4 for those). Options as route/4.

route_blockers(From, To, Doors) :-
    route_blockers(From, To, Doors, []).

route_blockers(From, To, Doors, Options) :-
    must_be_node(From),
    must_be_node(To),
    route_options(Options, From, Opts, Hazards),
    \+ avoided_end(To, From, Hazards),
    sync_graph,
    (   hestia_graph:'$route'(From, To, Opts, _, _, _, _, _)
    ->  Doors = []
    ;   hestia_graph:'$blockers'(From, To, Opts, [], First),
        findall(Alt,
                ( member(Avoid, First),
                  hestia_graph:'$blockers'(From, To, Opts, [Avoid], Alt)
                ),
                Alts),
        minimal_sets([First|Alts], Sets),
        member(Doors, Sets)
    ).

% Keep the first of equal sets, order by size (stably, so the optimal
% set leads its size), and drop any set that contains an earlier one.
minimal_sets(Sets0, Sets) :-
    map_list_to_pairs(length, Sets0, Keyed),
    keysort(Keyed, Sorted),
    pairs_values(Sorted, BySize),
    foldl(add_if_minimal, BySize, [], Rev),
    reverse(Rev, Sets).

add_if_minimal(Set, Kept, Kept) :-
    member(K, Kept),
    subset(K, Set),
    !.
add_if_minimal(Set, Kept, [Set|Kept]).

%!  reachable(+From, -Nodes) is det.
%!  reachable(+From, -Nodes, +Options) is det.
%
%   Nodes is the sorted list of nodes that have a route from From,
%   From included, under the door states, the observed hazards and
%   Options (as route/4).

reachable(From, Nodes) :-
    reachable(From, Nodes, []).

reachable(From, Nodes, Options) :-
    must_be_node(From),
    route_options(Options, From, Opts, _),
    sync_graph,
    hestia_graph:'$reachable'(From, Opts, Nodes).

%   Options, checked, as the term the foreign search takes:
%   opts(UnknownPolicy, Penalty, ClosedDoors, OpenDoors, AvoidNodes,
%   NodeCosts), and the observed hazards it applies, h(Id, Kind, Node,
%   Response) sorted by id, Response avoid or pass(Penalty) as for a
%   route from From (where a hazard to avoid is passed at 0). Hazards to
%   avoid join AvoidNodes; the others are NodeCosts, cost(Node, Penalty,
%   Id).
route_options(Options, From, opts(Unknown, Penalty, Closed, Open, Avoid, Costs), Hazards) :-
    must_be(list, Options),
    maplist(known_route_option, Options),
    option(unknown_doors(Unknown), Options, allow),
    must_be(atom, Unknown),
    (   memberchk(Unknown, [allow, forbid])
    ->  true
    ;   domain_error(unknown_doors_policy, Unknown)
    ),
    default_unknown_door_penalty(DefPenalty),
    option(unknown_door_penalty(Penalty), Options, DefPenalty),
    must_be(number, Penalty),
    (   Penalty >= 0
    ->  true
    ;   domain_error(non_negative_penalty, Penalty)
    ),
    option(closed(Closed), Options, []),
    option(open(Open), Options, []),
    must_be(list, Closed),
    must_be(list, Open),
    maplist(must_be_door, Closed),
    maplist(must_be_door, Open),
    option(avoid(Avoid0), Options, []),
    must_be(list, Avoid0),
    maplist(must_be_node, Avoid0),
    route_hazards(Options, From, Hazards),
    findall(N, member(h(_, _, N, avoid), Hazards), HazardNodes),
    append(Avoid0, HazardNodes, Avoid),
    findall(cost(N, P, Id), member(h(Id, _, N, pass(P)), Hazards), Costs).

route_hazards(Options, From, Hazards) :-
    option(hazards(Policy), Options, observe),
    must_be(atom, Policy),
    (   memberchk(Policy, [observe, ignore])
    ->  true
    ;   domain_error(hazards_policy, Policy)
    ),
    option(hazard_policies(Policies), Options, []),
    must_be(list, Policies),
    maplist(must_be_hazard_policy, Policies),
    (   Policy == ignore
    ->  Hazards = []
    ;   findall(h(Id, Kind, Node, R),
                ( observed_hazard(Id, Kind, Node, _, _),
                  hazard_response(Kind, Policies, R0),
                  (   R0 == avoid, Node == From -> R = pass(0) ; R = R0 )
                ),
                Hazards0),
        sort(Hazards0, Hazards)
    ).

must_be_hazard_policy(P) :-
    (   nonvar(P),
        P = hazard_policy(Kind, R),
        atom(Kind),
        nonvar(R),
        (   R == avoid
        ->  true
        ;   R = pass(Pen), number(Pen), Pen >= 0
        )
    ->  true
    ;   domain_error(hazard_policy, P)
    ).

known_route_option(Option) :-
    (   var(Option)
    ->  instantiation_error(Option)
    ;   functor(Option, Name, 1),
        memberchk(Name, [unknown_doors, unknown_door_penalty, closed, open, avoid,
                         hazards, hazard_policies, penalties, distance])
    ->  true
    ;   domain_error(route_option, Option)
    ).

%   The C++ graph mirrors the facts. Each half is reloaded only when the
%   database generation of its predicates differs from the one the
%   graph was built from. Reloading is serialised so that concurrent
%   queries do not build the same graph twice.
sync_graph :-
    topology_generation(TG),
    hestia_graph:'$generations'(CTG, _),
    (   TG == CTG
    ->  true
    ;   with_mutex(hestia_graph_sync, load_topology(TG))
    ),
    door_generation(DG),
    hestia_graph:'$generations'(_, CDG),
    (   DG == CDG
    ->  true
    ;   with_mutex(hestia_graph_sync, load_doors(DG))
    ).

%   Written out rather than aggregated: this runs before every query.
topology_generation(G) :-
    generation(house:room(_), G1),
    generation(house:door(_), G2),
    generation(house:interior(_), G3),
    generation(house:cross(_), G4),
    generation(house:connection(_,_,_,_), G5),
    G is max(max(G1, G2), max(max(G3, G4), G5)).

door_generation(G) :-
    generation(doors:state(_,_), G1),
    generation(house:closed(_), G2),
    G is max(G1, G2).

generation(Head, G) :-
    predicate_property(Head, last_modified_generation(G)),
    !.
generation(_, 0).

load_topology(G) :-
    door_generation(DG),
    non_open_doors(Doors),
    findall(N-T, node_type(N, T), Nodes),
    findall(e(A, B, D, R, C, AB, BA),
            ( house:connection(A, B, D, C),
              reverse_direction(D, R),
              pair_action(A, B, AB),
              pair_action(B, A, BA)
            ),
            Edges),
    hestia_graph:'$set_topology'(G, DG, Nodes, Edges, Doors).

pair_action(A, B, Action) :-
    (   node_type(A, TA), node_type(B, TB)
    ->  transition(TA, TB, Action)
    ;   Action = nd                     % an undeclared node: not a step
    ).

load_doors(G) :-
    non_open_doors(Pairs),
    hestia_graph:'$set_doors'(G, Pairs).

% For library(sandbox), used by `hestia query` and the console: keeping
% the C++ mirror of the facts in sync changes no Prolog-visible state, and
% the searches only read it.
:- multifile sandbox:safe_primitive/1.
sandbox:safe_primitive(routing:sync_graph).
sandbox:safe_primitive(hestia_graph:'$route'(_,_,_,_,_,_,_,_)).
sandbox:safe_primitive(hestia_graph:'$blockers'(_,_,_,_,_)).
sandbox:safe_primitive(hestia_graph:'$reachable'(_,_,_)).
