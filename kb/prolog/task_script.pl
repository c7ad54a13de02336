:- module(task_script,
          [ read_script/3,              % +File, -Script, -Diagnostics
            script_schema/2,            % ?Head, ?Doc
            install_script_tasks/1,     % +TaskFacts
            leg_route/4,                % +From, +To, +Policies, -Leg
            path_poses/2                % +Path, -Poses
          ]).
:- use_module(zone).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(house).
:- use_module(topology).
:- use_module(routing).
:- use_module(hazards).
:- use_module(facts).
:- use_module(source_text).
:- use_module(waypoints).

/** <module> Task scripts: a simulated morning for the controller

A task script says when a simulated run starts, where the robot is,
which tasks it serves (its own task/5 facts, or the house's), what
happens when (doors closing, people seen, hazards) and how long to run.
`hestia run SCRIPT` plays it. Like a facts file, a script is data: it
is read term by term with read_term/3, nothing in it is called, and
every problem is a diagnostic at its file:line:col (the same reader
limits and syntax messages as facts:load_house/2). script_schema/2
lists what a script may hold.

```
?- read_script('examples/scripts/thesis_morning.pl', Script, Diags).
Script = script(Start, robot(kitchen), ...), Diags = [].
```

The script is checked against the house that is loaded (house:*): the
doors, rooms, people and tasks it names must exist.
*/

%!  script_schema(?Head, ?Doc) is nondet.
%
%   Head is a script term with the types of its arguments; Doc says what
%   it means. A script holds exactly one start/2, robot/1 and run_for/1;
%   either tasks(house) or its own task/5 facts; any number of at/2.

script_schema(start(date, clock), "when the run starts (the house's local time, timezone/1): start(date(2026,12,13), 8:50)").
script_schema(robot(robot_start), "where the robot starts: a node (robot(kitchen)) or pose(X, Y, Yaw) in metres, radians").
script_schema(speed(speed), "the simulated base's speed in m/s (default 0.5, at most 3)").
script_schema(turn_rate(turn_rate), "how fast the base turns in place, rad/s (default 1.0, at most 10)").
script_schema(run_for(run_minutes), "how long the run lasts, in minutes (at most 1440)").
script_schema(tasks(task_source), "tasks(house): serve the house's task facts").
script_schema(task(id, id, id, node, schedule), "a task for this run, as in a facts file").
script_schema(task_duration(id, minutes), "a task's duration in minutes").
script_schema(task_priority(id, integer), "a task's priority").
script_schema(task_reminder(id, minutes), "a task's reminder lead in minutes").
script_schema(hazard_policy(id, hazard_response), "how to treat a kind of hazard on the route: avoid, or pass(Penalty)").
script_schema(at(clock, event), "an event at a time of the start day: at(9:01, door_closed(door_one)); times may be H:M or H:M:S").
script_schema(title(name), "a one-line title printed at the start").

event_doc("door_closed(Door), door_opened(Door), person_seen(Person, Room), \c
hazard(Id, Kind, Room, Shape), hazard_cleared(Id) or task_done(Task)").

%!  read_script(+File, -Script, -Diagnostics) is det.
%
%   Read and check File against script_schema/2 and the loaded house.
%   Script is
%
%     script(Start, Robot, Speed, TurnRate, End, Tasks, Events, Policies, Title)
%
%   with Start and End in seconds since the epoch; Robot node(N) or
%   pose(X, Y, Yaw); Tasks `house` or a list of task facts (task/5,
%   task_duration/2, task_priority/2, task_reminder/2); Events a list
%   of event(Time, Event, Line) sorted by time (stable, so the file's
%   order breaks ties); Policies a list of hazard_policy(Kind, Response);
%   Title a string ("" if none). Diagnostics are
%   diagnostic(File, Line, Col, Severity, Code, Message) as for facts;
%   Script is meaningful only if none is an error.

read_script(File, Script, Diagnostics) :-
    read_source(File, located_term, [document(script), noun(term),
                                     too_large("split the script")],
                Terms, Diags0),
    check_terms(Terms, File, Diags1),
    (   Diags0 == [], \+ memberchk(diagnostic(_,_,_,error,_,_), Diags1)
    ->  check_whole(Terms, File, Script, Diags2)
    ;   Script = none, Diags2 = []
    ),
    append([Diags0, Diags1, Diags2], Diags3),
    sort_diagnostics(Diags3, Diagnostics).

% t(Term, Vars, TermPos, Loc, Line, Col) for each term read; checked
% once all are read.
located_term(Term, Vars, TermPos, Loc, ok(t(Term, Vars, TermPos, Loc, Line, Col))) :-
    loc_line_col(Loc, Line, Col).

% Each term on its own: a known script term with well-typed arguments.
check_terms(Terms, File, Diags) :-
    convlist(term_problem(File), Terms, Diags).

term_problem(File, t(Term, Vars, Pos, Loc, Line, Col), D) :-
    (   not_data(Term)
    ->  D = diagnostic(File, Line, Col, error, directive,
                       "a task script is data: directives, queries and rules are not allowed; remove this line")
    ;   Vars = [Name=_|_]
    ->  format(string(M), "a script cannot hold variables, found ~w: write a name in lower case", [Name]),
        D = diagnostic(File, Line, Col, error, variable, M)
    ;   \+ ground(Term)
    ->  D = diagnostic(File, Line, Col, error, variable,
                       "a script cannot hold variables, found _: write the name of what is meant")
    ;   \+ callable(Term)
    ->  format(string(M), "~q is not a script term such as robot(kitchen).", [Term]),
        D = diagnostic(File, Line, Col, error, not_a_term, M)
    ;   functor(Term, F, A), functor(Schema, F, A), script_schema(Schema, _)
    ->  Term =.. [_|Args],
        Schema =.. [_|Types],
        nth1(N, Args, Arg), nth1(N, Types, Type),
        arg_problem(Type, Arg, Why),
        !,
        (   Type == event, event_arg(Arg, K)
        ->  sub_position(Pos, N, SubPos),
            arg_line_col(Loc, SubPos, K, ALine, ACol)
        ;   arg_line_col(Loc, Pos, N, ALine, ACol)
        ),
        format(string(M), "argument ~w of ~w/~w ~w", [N, F, A, Why]),
        (   sub_string(Why, 0, _, _, "names unknown") -> Code = unknown_name ; Code = type ),
        D = diagnostic(File, ALine, ACol, error, Code, M)
    ;   functor(Term, F, A),
        findall(S, ( script_schema(H, _), functor(H, SF, SA), format(atom(S), "~w/~w", [SF, SA]) ), Known),
        atomic_list_concat(Known, ', ', KnownText),
        format(string(M), "unknown script term ~w/~w; a script holds ~w", [F, A, KnownText]),
        D = diagnostic(File, Line, Col, error, unknown_term, M)
    ).

not_data((:- _)).
not_data((?- _)).
not_data((_ :- _)).
not_data((_ --> _)).

% The position of argument N of a term at Pos.
sub_position(term_position(_, _, _, _, ArgsPos), N, SubPos) :-
    nth1(N, ArgsPos, SubPos),
    !.
sub_position(Pos, _, Pos).

% Which argument of an event is wrong (to point at it), if one is.
event_arg(E, K) :-
    compound(E),
    compound_name_arity(E, Name, Arity),
    memberchk(Name/Arity, [door_closed/1, door_opened/1, person_seen/2, hazard/4,
                           hazard_cleared/1, task_done/1]),
    arg(K, E, A),
    once(event_part_problem(Name, K, A)).

event_part_problem(door_closed, 1, D) :- known(door, D, _).
event_part_problem(door_opened, 1, D) :- known(door, D, _).
event_part_problem(person_seen, 1, P) :- known(person, P, _).
event_part_problem(person_seen, 2, R) :- known(room, R, _).
event_part_problem(hazard, 1, Id) :- \+ ( atom(Id), Id \== [], \+ house:hazard(Id, _, _, _) ).
event_part_problem(hazard, 2, K) :- \+ ( atom(K), K \== [] ).
event_part_problem(hazard, 3, R) :- known(room, R, _).
event_part_problem(hazard, 4, S) :- \+ facts:valid_arg(shape, S).
event_part_problem(hazard_cleared, 1, Id) :- \+ atom(Id).
event_part_problem(task_done, 1, T) :- \+ atom(T).

% arg_problem(+Type, +Arg, -Why): Why says what is wrong with Arg, or
% unknown(Kind, Name) for a name the house does not know.
arg_problem(date, date(Y, M, D), _) :-
    integer(Y), integer(M), integer(D),
    catch(date_time_stamp(date(Y, M, D, 0, 0, 0, 0, -, -), _), _, fail),
    between(1, 12, M), between(1, 31, D),
    !, fail.
arg_problem(date, X, W) :- !, must(X, "a date such as date(2026, 12, 13)", W).
arg_problem(clock, X, _) :- clock_seconds(X, _), !, fail.
arg_problem(clock, X, W) :- !, must(X, "a time of day such as 9:05 or 9:05:30 (UTC)", W).
arg_problem(robot_start, pose(X, Y, Yaw), _) :- finite(X), finite(Y), finite(Yaw), !, fail.
arg_problem(robot_start, N, W) :-
    atom(N), !,
    (   known(node, N, W)
    ->  true
    ;   \+ house:waypoint(N, _, _, _),
        format(string(W), "names node ~w, which has no waypoint/4 in the facts: give pose(X, Y, Yaw) instead", [N])
    ).
arg_problem(robot_start, X, W) :- !, must(X, "a node such as kitchen, or pose(X, Y, Yaw)", W).
arg_problem(speed, X, _) :- finite(X), X > 0, X =< 3, !, fail.
arg_problem(speed, X, W) :- !, must(X, "a speed in m/s, greater than 0 and at most 3", W).
arg_problem(turn_rate, X, _) :- finite(X), X > 0, X =< 10, !, fail.
arg_problem(turn_rate, X, W) :- !, must(X, "a turn rate in rad/s, greater than 0 and at most 10", W).
arg_problem(run_minutes, X, _) :- finite(X), X > 0, X =< 1440, !, fail.
arg_problem(run_minutes, X, W) :- !, must(X, "a number of minutes greater than 0 and at most 1440", W).
arg_problem(task_source, house, _) :- !, fail.
arg_problem(task_source, X, W) :- !, must(X, "house", W).
arg_problem(hazard_response, avoid, _) :- !, fail.
arg_problem(hazard_response, pass(P), _) :- finite(P), P >= 0, !, fail.
arg_problem(hazard_response, X, W) :- !, must(X, "avoid or pass(Penalty), Penalty a number >= 0", W).
arg_problem(event, E, W) :- !, event_problem(E, W).
arg_problem(node, X, W) :- atom(X), X \== [], !, known(node, X, W).
arg_problem(Type, X, W) :-
    \+ facts:valid_arg(Type, X),
    facts:type_description(Type, What),
    must(X, What, W).

must(X, What, W) :- format(string(W), "must be ~w, not ~q", [What, X]).

event_problem(door_closed(D), W) :- !, known(door, D, W).
event_problem(door_opened(D), W) :- !, known(door, D, W).
event_problem(person_seen(P, R), W) :- !, ( known(person, P, W) -> true ; known(room, R, W) ).
event_problem(hazard(Id, K, R, Shape), W) :-
    !,
    (   \+ ( atom(Id), Id \== [] ) -> must(Id, "a hazard id (an atom)", W)
    ;   \+ ( atom(K), K \== [] ) -> must(K, "a hazard kind (an atom such as spill)", W)
    ;   known(room, R, W) -> true
    ;   \+ facts:valid_arg(shape, Shape) -> must(Shape, "circle(X, Y, Radius) or polygon([point(X, Y), ...])", W)
    ;   house:hazard(Id, _, _, _) -> format(string(W), "names ~w, a hazard of the facts; give the observed one another id", [Id])
    ).
event_problem(hazard_cleared(Id), W) :- !, \+ atom(Id), must(Id, "a hazard id", W).
event_problem(task_done(T), W) :- !, \+ atom(T), must(T, "a task id", W).
event_problem(E, W) :-
    event_doc(Doc),
    format(string(W), "must be an event: ~w, not ~q", [Doc, E]).

% known(+Kind, +Name, -Why): fails if Name is a known Kind.
known(Kind, Name, W) :-
    (   atom(Name), is_kind(Kind, Name)
    ->  fail
    ;   atom(Name)
    ->  findall(N, is_kind(Kind, N), Ns),
        topology:closest_names(Name, Ns, 3, Close),
        (   Close = []
        ->  format(string(W), "names unknown ~w ~w", [Kind, Name])
        ;   atomic_list_concat(Close, ', ', CloseText),
            format(string(W), "names unknown ~w ~w; did you mean ~w?", [Kind, Name, CloseText])
        )
    ;   format(string(W), "must be a ~w name, not ~q", [Kind, Name])
    ).

is_kind(node, N) :- node(N).
is_kind(door, N) :- house:door(N).
is_kind(room, N) :- house:room(N).
is_kind(person, N) :- house:person(N, _).

finite(X) :- number(X), X =:= X, abs(X) =\= inf.

clock_seconds(H:M, S) :- integer(H), integer(M), between(0, 23, H), between(0, 59, M), !, S is H*3600 + M*60.
clock_seconds(H:M:Sec, S) :-
    integer(H), integer(M), integer(Sec),
    between(0, 23, H), between(0, 59, M), between(0, 59, Sec),
    S is H*3600 + M*60 + Sec.

% The script as a whole: one of each required term, tasks from one
% source, names of tasks known, events within the run.
check_whole(Terms, File, Script, Diags) :-
    findall(T-L-C, member(t(T, _, _, _, L, C), Terms), Located),
    once_term(start(_, _), "start(date(2026,12,13), 8:50)", Located, File, StartT, D1),
    once_term(robot(_), "robot(kitchen)", Located, File, RobotT, D2),
    once_term(run_for(_), "run_for(30)", Located, File, RunT, D3),
    optional_once(speed(_), Located, File, speed(0.5), speed(Speed), D4),
    optional_once(turn_rate(_), Located, File, turn_rate(1.0), turn_rate(Turn), D5),
    optional_once(title(_), Located, File, title(""), title(Title0), D6),
    (   string(Title0) -> Title = Title0 ; atom_string(Title0, Title) ),
    tasks_of(Located, File, Tasks, TaskIds, D7),
    append([D1, D2, D3, D4, D5, D6, D7], D0),
    (   D0 == []
    ->  StartT = start(date(Y, Mo, Dd), Clock),
        date_time_stamp(date(Y, Mo, Dd, 0, 0, 0, 0, -, -), Day0),
        Day is integer(Day0),
        clock_seconds(Clock, CS),
        script_time(Day, CS, Start),
        RunT = run_for(Minutes),
        End is Start + round(Minutes * 60),
        robot_term(RobotT, Robot),
        findall(hazard_policy(K, R), member(hazard_policy(K, R)-_-_, Located), Policies),
        events_of(Located, File, Day, Start, End, TaskIds, Events0, D8),
        sort(1, @=<, Events0, Events),
        (   memberchk(diagnostic(_, _, _, error, _, _), D8)
        ->  Script = none
        ;   Script = script(Start, Robot, Speed, Turn, End, Tasks, Events, Policies, Title)
        ),
        Diags = D8
    ;   Script = none, Diags = D0
    ).

%   script_time(+Day, +ClockSeconds, -Stamp): a script's clock time on
%   its day (Day: the local midnight as wall seconds) in UTC. A script's
%   dates and times are the house's local time, as its tasks' are
%   (zone:house_zone/1), so a run and the rules agree on what is due.
script_time(Day, CS, Stamp) :-
    house_zone(Z),
    L is Day + CS,
    local_to_utc(Z, L, Stamp).

robot_term(robot(pose(X, Y, Yaw)), pose(X, Y, Yaw)) :- !.
robot_term(robot(N), node(N)).

once_term(Pattern, Example, Located, File, Term, Diags) :-
    findall(Pattern-L-C, member(Pattern-L-C, Located), Found),
    functor(Pattern, F, A),
    (   Found = [Term-_-_]
    ->  Diags = []
    ;   Found = []
    ->  format(string(M), "the script has no ~w/~w; add one, e.g. ~w.", [F, A, Example]),
        Diags = [diagnostic(File, 1, 1, error, missing, M)]
    ;   Found = [_, _-L-C|_],
        format(string(M), "a second ~w/~w; a script has exactly one", [F, A]),
        Diags = [diagnostic(File, L, C, error, duplicate, M)]
    ).

optional_once(Pattern, Located, File, Default, Term, Diags) :-
    findall(Pattern-L-C, member(Pattern-L-C, Located), Found),
    functor(Pattern, F, A),
    (   Found = [] -> Term = Default, Diags = []
    ;   Found = [Term-_-_] -> Diags = []
    ;   Found = [_, _-L-C|_],
        % Term too: the caller reads it before it looks at Diags (two
        % title/1 terms left it unbound for atom_string/2: fuzz finding 22).
        Term = Default,
        format(string(M), "a second ~w/~w; a script has at most one", [F, A]),
        Diags = [diagnostic(File, L, C, error, duplicate, M)]
    ).

task_fact(task(_, _, _, _, _)).
task_fact(task_duration(_, _)).
task_fact(task_priority(_, _)).
task_fact(task_reminder(_, _)).

tasks_of(Located, File, Tasks, Ids, Diags) :-
    findall(T-L-C, ( member(T-L-C, Located), task_fact(T) ), Own),
    findall(L-C, member(tasks(house)-L-C, Located), Refs),
    (   Refs = [_|_], Own = [_-L-C|_]
    ->  Diags = [diagnostic(File, L, C, error, tasks_twice,
                            "the script says tasks(house) and lists its own tasks; keep one of the two")]
    ;   Refs = [_, L-C|_]
    ->  Diags = [diagnostic(File, L, C, error, duplicate, "a second tasks(house)")]
    ;   Refs = [_]
    ->  Tasks = house, Diags = [],
        findall(Id, house:task(Id, _, _, _, _), Ids)
    ;   Own = []
    ->  Diags = [diagnostic(File, 1, 1, error, no_tasks,
                            "the script has no tasks: add tasks(house) to serve the house's tasks, or task/5 facts")]
    ;   findall(Id, member(task(Id, _, _, _, _)-_-_, Own), Ids),
        convlist(own_task_problem(File, Ids), Own, Diags0),
        duplicate_task_problems(Own, File, Diags1),
        append(Diags0, Diags1, Diags),
        own_terms(Own, Tasks)
    ).

own_terms(Own, Tasks) :- findall(T, member(T-_-_, Own), Tasks).

own_task_problem(File, _, task(Id, P, _, R, _)-L-C, D) :-
    (   known(person, P, W) -> true
    ;   known(room, R, W)
    ),
    format(string(M), "task ~w ~w", [Id, W]),
    D = diagnostic(File, L, C, error, unknown_name, M).
own_task_problem(File, Ids, T-L-C, D) :-
    T =.. [F, Id, _], F \== task,
    \+ memberchk(Id, Ids),
    format(string(M), "~w/2 of ~w, which is not a task of this script", [F, Id]),
    D = diagnostic(File, L, C, error, unknown_task, M).

duplicate_task_problems(Own, File, Diags) :-
    findall(diagnostic(File, L, C, error, duplicate, M),
            ( nth1(I, Own, T-L-C), T =.. [F, Id|_],
              nth1(J, Own, T2-_-_), J < I, T2 =.. [F, Id|_],
              format(string(M), "a second ~w for ~w", [F, Id]) ),
            Diags).

events_of(Located, File, Day, Start, End, TaskIds, Events, Diags) :-
    findall(X, ( member(at(Clock, E)-L-C, Located),
                 clock_seconds(Clock, CS),
                 script_time(Day, CS, T),
                 event_at(T, E, L, C, File, Start, End, TaskIds, X) ),
            Xs),
    partition(is_event, Xs, Events, Diags).

is_event(event(_, _, _)).

event_at(T, _, L, C, File, Start, _, _, diagnostic(File, L, C, error, before_start, M)) :-
    T < Start, !,
    M = "this event is before the start of the run; give a later time or an earlier start/2".
event_at(T, _, L, C, File, _, End, _, diagnostic(File, L, C, warning, after_end, M)) :-
    T > End, !,
    M = "this event is after the end of the run (run_for/1) and never happens".
event_at(_, task_done(Id), L, C, File, _, _, Ids, diagnostic(File, L, C, error, unknown_task, M)) :-
    \+ memberchk(Id, Ids), !,
    atomic_list_concat(Ids, ', ', IdsText),
    format(string(M), "task_done names unknown task ~w; the run's tasks are ~w", [Id, IdsText]).
event_at(T, E, L, _, _, _, _, _, event(T, E, L)).

%!  install_script_tasks(+TaskFacts) is det.
%
%   Replace the house's task facts (task/5, task_duration/2,
%   task_priority/2, task_reminder/2) with TaskFacts, in one transaction,
%   for the run of a script that lists its own tasks. The terms must
%   come from read_script/3, which has checked them.
%
%   @error domain_error(task_fact, F) for anything else.

install_script_tasks(Facts) :-
    must_be(list, Facts),
    forall(member(F, Facts), ( task_fact(F) -> true ; domain_error(task_fact, F) )),
    transaction(( retractall(house:task(_, _, _, _, _)),
                  retractall(house:task_duration(_, _)),
                  retractall(house:task_priority(_, _)),
                  retractall(house:task_reminder(_, _)),
                  forall(member(F, Facts), assertz(house:F)) )).

%!  leg_route(+From, +To, +Policies, -Leg) is det.
%
%   Leg is how the robot gets from From to To under the current door
%   states and the observed hazards, as routing:route/4 applies them with
%   the script's hazard_policy/2 terms (Policies; see
%   hazards:hazard_response/3):
%
%     - route(Path, Actions, Directions, Cost, Penalties)
%       Penalties is route/4's breakdown of Cost: unknown_door(Door, C)
%       and hazard(Id, Kind, Room, C) for each hazard passed (a hazard to
%       avoid in From's room is passed at 0: the robot is there already);
%     - blocked(Doors)
%       no route: opening Doors (a smallest set) would give one;
%     - hazard_blocked(Ids)
%       every route crosses a room with a hazard to avoid (Ids, those on
%       the route there would be without hazards), or To holds one;
%     - disconnected
%       not connected even with every door open.

leg_route(From, To, Policies, Leg) :-
    Options = [hazard_policies(Policies)],
    (   route(From, To, route(P, A, D, C), [penalties(Pens)|Options])
    ->  Leg = route(P, A, D, C, Pens)
    ;   route_hazard_blockers(From, To, Ids, Options)
    ->  Leg = hazard_blocked(Ids)
    ;   route_blockers(From, To, Doors, [hazards(ignore)])
    ->  Leg = blocked(Doors)
    ;   Leg = disconnected
    ).

%!  path_poses(+Path, -Poses) is det.
%
%   Poses are pose(Node, X, Y, Yaw) for the nodes of Path, each facing
%   the next and the last with its node's yaw, as waypoints:route_poses/4
%   gives them for a route.
%
%   @error existence_error(waypoint, Node) for a node without waypoint/4.

path_poses(Path, Poses) :-
    must_be(list, Path),
    maplist(waypoints:node_pose, Path, Raw),
    (   Raw == [] -> Poses = [] ; waypoints:facing(Raw, Poses) ).
