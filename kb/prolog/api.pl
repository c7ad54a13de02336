:- module(api,
          [ % the engine's plumbing (kb/src/engine.cpp)
            parse_goal/3,               % +Text, -Goal, -Bindings
            message_text/2,             % +Term, -String
            load_rules/1,               % +File
            limited_call/2,             % :Goal, +Limits
            limited_query/2,            % :Goal, +Limits
            load_house/2,               % +Files, -Diagnostics
            check_house/3,              % +Files, -Facts, -Diagnostics
            % robot-set state (robot_state.pl)
            clear_robot_state/0,
            robot_state_snapshot/1,     % -Snapshot
            restore_robot_state/1,      % +Snapshot
            % the house facts
            room/1,                     % ?Room
            door/1,                     % ?Door
            connection/4,               % ?From, ?To, ?Direction, ?Cost
            waypoint/4,                 % ?Node, ?X, ?Y, ?Yaw
            region/2,                   % ?Room, ?Polygon
            door_width/2,               % ?Door, ?Width
            hazard/4,                   % ?Id, ?Kind, ?Room, ?Shape
            person/2,                   % ?Id, ?Name
            map/1,                      % ?File
            task/5,                     % ?Id, ?Person, ?Activity, ?Room, ?Schedule
            must_be_node/1,             % @Node
            suggestions/3,              % +Kind, +Name, -Names
            node/1,                     % ?Node
            % doors
            door_state/2,               % ?Door, ?State
            door_state/4,               % ?Door, ?State, ?Source, ?Time
            check_door_state/2,         % +Door, +State
            set_door_state/4,           % +Door, +State, +Source, +Time
            % hazards
            hazard_zone/5,              % ?Id, ?Kind, ?Room, ?Shape, ?Origin
            observed_hazard/5,          % ?Id, ?Kind, ?Room, ?Shape, ?Confidence
            check_observed_hazard/5,    % +Id, +Kind, +Room, +Shape, +Confidence
            add_observed_hazard/5,      % +Id, +Kind, +Room, +Shape, +Confidence
            remove_observed_hazard/1,   % +Id
            hazard_status/5,            % +Id, +Time, +Now, +Options, -Status
            shape_term/2,               % +Text, -Shape
            room_at/3,                  % +X, +Y, -Room
            % people
            person_seen/3,              % ?Person, ?Room, ?Time
            check_sighting/3,           % +Person, +Room, +Time
            see_person/3,               % +Person, +Room, +Time
            person_location/3,          % +Person, -Room, -How
            enroll_person/2,            % +Person, +Name
            forget_person/1,            % +Person
            declared_person/1,          % +Person
            % objects
            object/4,                   % ?Id, ?Label, ?Room, ?Box
            check_object/4,             % +Id, +Label, +Room, +Box
            replace_objects/1,          % +Objects
            % routes and poses
            route/3,                    % +From, +To, -Route
            route/4,                    % +From, +To, -Route, +Options
            route_blockers/3,           % +From, +To, -Doors
            route_blockers/4,           % +From, +To, -Doors, +Options
            route_hazard_blockers/4,    % +From, +To, -Hazards, +Options
            reachable/2,                % +From, -Nodes
            reachable/3,                % +From, -Nodes, +Options
            route_poses/3,              % +From, +To, -Poses
            % tasks and task scripts
            house_zone/1,               % -Zone
            due_tasks/2,                % +Now, -Tasks
            task_window/4,              % +Task, +Now, -Start, -End
            task_preference/4,          % +Now, +First, +Second, -Why
            read_script/3,              % +File, -Script, -Diagnostics
            install_script_tasks/1,     % +TaskFacts
            hazard_response/3,          % +Kind, +Policies, -Response
            leg_route/4,                % +From, +To, +Policies, -Leg
            path_poses/2,               % +Path, -Poses
            % house tests
            house_test_results/4,       % +File, +Limits, +Only, -Result
            % the console
            unknown_predicate_text/2,   % +PI, -Text
            visible_predicate/1         % ?Name/Arity
          ]).
:- use_module(library(error)).
:- reexport(host, [parse_goal/3, message_text/2, load_rules/1]).
:- reexport(limited_call, [limited_call/2, limited_query/2]).
:- reexport(facts, [load_house/2, check_house/3]).
:- reexport(robot_state, [clear_robot_state/0, robot_state_snapshot/1, restore_robot_state/1]).
:- reexport(house, [room/1, door/1, connection/4, waypoint/4, region/2, door_width/2,
                    hazard/4, person/2, map/1, task/5]).
:- reexport(topology, [must_be_node/1, node/1]).
:- use_module(topology, [closest_nodes/3, closest_names/4]).
:- reexport(doors, [door_state/2, door_state/4, check_door_state/2, set_door_state/4]).
:- reexport(hazards, [hazard_zone/5, observed_hazard/5, check_observed_hazard/5,
                      add_observed_hazard/5, remove_observed_hazard/1, hazard_status/5,
                      room_at/3, hazard_response/3]).
:- reexport(people, [person_seen/3, check_sighting/3, see_person/3, person_location/3,
                     enroll_person/2, forget_person/1]).
:- use_module(people, [enrolled_person/2]).
:- reexport(objects, [object/4, check_object/4, replace_objects/1]).
:- reexport(routing, [route/3, route/4, route_blockers/3, route_blockers/4,
                      route_hazard_blockers/4, reachable/2, reachable/3]).
:- reexport(waypoints, [route_poses/3]).
:- reexport(zone, [house_zone/1]).
:- reexport(tasks, [due_tasks/2, task_window/4, task_preference/4]).
:- reexport(task_script, [read_script/3, install_script_tasks/1, leg_route/4, path_poses/2]).
:- reexport(house_tests, [house_test_results/4]).
:- reexport(house_test_messages, [unknown_predicate_text/2, visible_predicate/1]).

/** <module> The knowledge base as C++ sees it

Every predicate the C++ side calls is exported here, and C++ calls no
other (kb/src/api.cpp holds all of its goal text, qualified `api:`).
Most are the rule modules' own exports, re-exported so that this list is
the one place to read what C++ depends on; the few defined here
(suggestions/3, shape_term/2, declared_person/1) join what C++ used to
spell out itself. The rule modules document each re-exported predicate;
its mode is repeated in the export list above. Errors are library(error)
terms, as the rule modules throw them.

The goals a person types (the console, `hestia query`, house test
bodies) are not limited to this list: they run in module user, where
every rule module's exports are visible.

```
?- api:route(kitchen, bedroom, route(Path, _, _, Cost)).
?- api:suggestions(door, door_on, Names).
Names = [door_one].
```
*/

%!  suggestions(+Kind, +Name, -Names) is det.
%
%   Names are at most three declared names of Kind (`door`, `node` or
%   `person`) closest to Name by edit distance (topology:closest_nodes/3),
%   closest first: the "did you mean" of an unknown name.
%
%   @error domain_error(name_kind, Kind) for another Kind.
%   @error type_error(atomic, Name).

suggestions(Kind, Name, Names) :-
    must_be(atom, Kind),
    must_be(atomic, Name),
    (   Kind == node
    ->  closest_nodes(Name, 3, Names)
    ;   known_names(Kind, Known)
    ->  closest_names(Name, Known, 3, Names)
    ;   domain_error(name_kind, Kind)
    ).

known_names(door, Doors) :-
    findall(D, house:door(D), Doors).
known_names(person, People) :-
    findall(P, house:person(P, _), People).

%!  shape_term(+Text, -Shape) is det.
%
%   Shape is the ground term written in Text, e.g. "circle(4.0, 0.2,
%   0.3)": how a hazard's shape comes from the state store or a command
%   line. Whether it is a valid shape is for check_observed_hazard/5.
%
%   @error syntax_error(What) if Text is not a term.
%   @error instantiation_error if it has variables.

shape_term(Text, Shape) :-
    parse_goal(Text, Shape0, _),
    must_be(ground, Shape0),
    Shape = Shape0.

%!  declared_person(+Person) is semidet.
%
%   True if the house facts declare Person (house:person/2), as opposed
%   to an enrolment having made Person known (people:enroll_person/2).

declared_person(Person) :-
    must_be(atom, Person),
    house:person(Person, _),
    \+ enrolled_person(Person, _).
