:- module(tasks,
          [ task_occurrence/3,          % ?Task, +Now, -Start
            due_task/2,                 % +Now, ?Task
            due_tasks/2,                % +Now, -Tasks
            next_task/3,                % +Person, +Now, -Task
            next_task/4,                % +Person, +Now, -Task, -Start
            task_conflict/4,            % +Now, -Chosen, -Deferred, -Why
            task_preference/4,          % +Now, +First, +Second, -Why
            task_plan/3,                % +Task, +RobotNode, -Plan
            task_window/4               % +Task, +Now, -Start, -End
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).
:- use_module(house).
:- use_module(routing).
:- use_module(people).
:- use_module(zone).

/** <module> Scheduled tasks: what is due, what is next, how to get there

Tasks are caretaker facts, house:task(Id, Person, Activity, Room,
Schedule), with optional house:task_duration(Id, Minutes) (default 15),
house:task_priority(Id, P) (an integer, higher first; default 0) and
house:task_reminder(Id, Minutes) (how long before the start the task is
already due; default 0). A Schedule is one of:

  - at(date(Y, M, D), H:Min)   once
  - daily(H:Min)
  - weekly(Days, H:Min)        Days a list of mon, tue, wed, thu, fri, sat, sun
  - every(Minutes)             from midnight, every Minutes

Times are seconds since the Unix epoch; dates and clock times are the
house's local time (zone:house_zone/1: its timezone/1 fact, else the
machine's zone), so a daily(9:00) is at 09:00 local all year.

```
?- date_time_stamp(date(2026,12,13,9,0,0,0,-,-), Now), due_task(Now, T).
T = medication.
```
*/

duration(Task, Seconds) :-
    ( house:task_duration(Task, Min) -> true ; Min = 15 ),
    Seconds is Min * 60.
reminder(Task, Seconds) :-
    ( house:task_reminder(Task, Min) -> true ; Min = 0 ),
    Seconds is Min * 60.
priority(Task, P) :-
    ( house:task_priority(Task, P0) -> P = P0 ; P = 0 ).

%!  task_occurrence(?Task, +Now, -Start) is nondet.
%
%   Start is the start of an occurrence of Task that has not ended at Now
%   (Start + duration > Now), the earliest first; at most the next few
%   occurrences are given (within eight days).

task_occurrence(Task, Now, Start) :-
    must_be(number, Now),
    house:task(Task, _, _, _, Schedule),
    duration(Task, Duration),
    findall(S, ( candidate(Schedule, Now, S), S + Duration > Now ), Starts0),
    sort(Starts0, Starts),
    member(Start, Starts).

% Candidates are computed in the house's local wall time (seconds
% counted as if local time were UTC, where every day is 86400 s long),
% then turned into UTC: a daily 09:00 is 09:00 local on the days the
% clocks change too.
candidate(at(date(Y, M, D), H:Min), _, S) :-
    house_zone(Z),
    date_time_stamp(date(Y, M, D, H, Min, 0, 0, -, -), L0),
    L is integer(L0),
    local_to_utc(Z, L, S).
candidate(daily(H:Min), Now, S) :-
    day_start(Now, Z, Day),
    between(-1, 1, K),
    L is Day + K * 86400 + H * 3600 + Min * 60,
    local_to_utc(Z, L, S).
candidate(weekly(Days, H:Min), Now, S) :-
    day_start(Now, Z, Day),
    between(-7, 7, K),
    L0 is Day + K * 86400,
    stamp_date_time(L0, date(Y, M, D, _, _, _, _, _, _), 'UTC'),
    day_of_the_week(date(Y, M, D), WD),
    house:week_day(Name, WD),
    memberchk(Name, Days),
    L is L0 + H * 3600 + Min * 60,
    local_to_utc(Z, L, S).
candidate(every(Minutes), Now, S) :-
    day_start(Now, Z, Day),
    utc_offset(Z, Now, Off),
    Period is Minutes * 60,
    K0 is (integer(Now) + Off - Day) // Period,
    between(-1, 1, DK),
    K is K0 + DK,
    K >= 0,
    L is Day + K * Period,
    local_to_utc(Z, L, S).

%   day_start(+Now, -Zone, -Day): Day is the local midnight of the day
%   Now is in, in the house's zone Zone, as local wall seconds.
day_start(Now, Zone, Day) :-
    house_zone(Zone),
    utc_offset(Zone, Now, Off),
    Local is Now + Off,
    stamp_date_time(Local, date(Y, M, D, _, _, _, _, _, _), 'UTC'),
    date_time_stamp(date(Y, M, D, 0, 0, 0, 0, -, -), Day0),
    Day is integer(Day0).

%!  due_task(+Now, ?Task) is nondet.
%
%   Task is due at Now: Now is within its reminder lead before a start,
%   or between the start and the end of that occurrence.

due_task(Now, Task) :-
    house:task(Task, _, _, _, _),
    reminder(Task, Lead),
    once(( task_occurrence(Task, Now, Start), Start - Lead =< Now )).

%!  due_tasks(+Now, -Tasks) is det.
%
%   Tasks are the tasks due at Now in the order the robot should serve
%   them: higher priority first, then earlier start, then by id.

due_tasks(Now, Tasks) :-
    findall(k(NegP, Start, T)-T,
            ( due_task(Now, T),
              priority(T, P), NegP is -P,
              once(task_occurrence(T, Now, Start)) ),
            Keyed),
    keysort(Keyed, Sorted),
    pairs_values(Sorted, Tasks).

%!  task_conflict(+Now, -Chosen, -Deferred, -Why) is nondet.
%
%   Two or more tasks are due at Now: Chosen is served first, Deferred
%   waits, and Why is a string that says why.

task_conflict(Now, Chosen, Deferred, Why) :-
    due_tasks(Now, [Chosen|Others]),
    member(Deferred, Others),
    task_preference(Now, Chosen, Deferred, Why).

%!  task_preference(+Now, +First, +Second, -Why) is semidet.
%
%   Of two tasks due at Now, First is served before Second (the order
%   of due_tasks/2), and Why is a string that says why. Fails if Second
%   comes first. The controller asks this for the tasks still open, once
%   those already done are out of the way.

task_preference(Now, First, Second, Why) :-
    priority(First, PF),
    priority(Second, PS),
    once(task_occurrence(First, Now, SF)),
    once(task_occurrence(Second, Now, SS)),
    (   PF > PS
    ->  format(string(Why), "~w has priority ~w, over ~w's ~w", [First, PF, Second, PS])
    ;   PF =:= PS, SF < SS
    ->  format(string(Why), "same priority; ~w started first", [First])
    ;   PF =:= PS, SF =:= SS, First @< Second
    ->  format(string(Why), "same priority and start; ~w comes first by name", [First])
    ).

%!  next_task(+Person, +Now, -Task) is semidet.
%!  next_task(+Person, +Now, -Task, -Start) is semidet.
%
%   Task is Person's next task at Now: the one whose next occurrence that
%   has not ended starts first (ties: higher priority, then id).

next_task(Person, Now, Task) :-
    next_task(Person, Now, Task, _).

next_task(Person, Now, Task, Start) :-
    must_be(atom, Person),
    findall(k(S, NegP, T)-(T-S),
            ( house:task(T, Person, _, _, _),
              once(task_occurrence(T, Now, S)),
              priority(T, P), NegP is -P ),
            Keyed),
    keysort(Keyed, [_-(Task-Start)|_]).

%!  task_plan(+Task, +RobotNode, -Plan) is det.
%
%   Plan says how the robot serves Task starting at RobotNode: find the
%   person (where they were last seen, else their default room), then
%   guide them to the task's room. Plan is one of
%
%     - plan(Task, person_at(Room, How), ToPerson, Guide)
%       ToPerson and Guide are route(Path, Actions, Directions, Cost)
%       terms (route/3);
%     - unreachable(Task, Leg, Blockers)
%       Leg (to_person or guide) has no route; Blockers is the smallest
%       set of doors whose opening would give one ([] if none would);
%     - unknown_location(Task, Person)
%       the person was never seen and has no default room.
%
%   @error existence_error(task, Task) if there is no such task.

task_plan(Task, Robot, Plan) :-
    (   house:task(Task, Person, _, Room, _)
    ->  true
    ;   existence_error(task, Task)
    ),
    (   person_location(Person, Where, How)
    ->  (   route(Robot, Where, ToPerson)
        ->  (   route(Where, Room, Guide)
            ->  Plan = plan(Task, person_at(Where, How), ToPerson, Guide)
            ;   blockers(Where, Room, B),
                Plan = unreachable(Task, guide, B)
            )
        ;   blockers(Robot, Where, B),
            Plan = unreachable(Task, to_person, B)
        )
    ;   Plan = unknown_location(Task, Person)
    ).

blockers(From, To, Doors) :-
    (   route_blockers(From, To, Doors0)
    ->  Doors = Doors0
    ;   Doors = []
    ).

%!  task_window(+Task, +Now, -Start, -End) is semidet.
%
%   Start and End bound the first occurrence of Task that has not ended
%   at Now (task_occurrence/3 and the task's duration, 15 minutes unless
%   house:task_duration/2 says otherwise). Fails if it has none.

task_window(Task, Now, Start, End) :-
    once(task_occurrence(Task, Now, Start)),
    duration(Task, D),
    End is Start + D.
