:- module(house,
          [ room/1,                     % ?Room
            door/1,                     % ?Door
            interior/1,                 % ?Node
            cross/1,                    % ?Node
            connection/4,               % ?From, ?To, ?Direction, ?Cost
            closed/1,                   % ?Door
            waypoint/4,                 % ?Node, ?X, ?Y, ?Yaw
            region/2,                   % ?Room, ?Polygon
            door_width/2,               % ?Door, ?Width
            hazard/4,                   % ?Id, ?Kind, ?Room, ?Shape
            person/2,                   % ?Id, ?Name
            default_room/2,             % ?Person, ?Room
            map/1,                      % ?File
            task/5,                     % ?Id, ?Person, ?Activity, ?Room, ?Schedule
            task_duration/2,            % ?Task, ?Minutes
            task_priority/2,            % ?Task, ?Priority
            task_reminder/2,            % ?Task, ?Minutes
            timezone/1,                 % ?Zone
            valid_schedule/1,           % @Schedule
            week_day/2,                 % ?Name, ?Number
            fact_schema/2,              % ?Head, ?Doc
            fact_type/1                 % ?Type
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
    closed/1,
    waypoint/4,
    region/2,
    door_width/2,
    hazard/4,
    person/2,
    default_room/2,
    map/1,
    task/5,
    task_duration/2,
    task_priority/2,
    task_reminder/2,
    timezone/1.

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

%!  waypoint(?Node, ?X, ?Y, ?Yaw) is nondet.
%   The metric pose of Node in the map frame (ROS REP-103: x east, y
%   north, metres; Yaw in radians, counter-clockwise from x).
%!  region(?Room, ?Polygon) is nondet.
%   The floor area of Room: a list of at least three point(X, Y)
%   vertices in metres, map frame, in order around the room.
%!  door_width(?Door, ?Width) is nondet.
%   The clear width of Door's doorway, in metres.
%!  hazard(?Id, ?Kind, ?Room, ?Shape) is nondet.
%   A static hazard a caretaker marked (a stove, stairs): Kind is an
%   atom, Room the room it is in, Shape circle(X, Y, Radius) or
%   polygon(Points) in metres, map frame.
%!  person(?Id, ?Name) is nondet.
%   A person the robot serves: Id an atom, Name an atom or string.
%!  default_room(?Person, ?Room) is nondet.
%   Where Person usually is, when the robot has not seen them.

%!  map(?File) is nondet.
%   The occupancy map of the house (a ROS map_server YAML file). Written
%   relative to the facts file; held here as an absolute path.

%!  task(?Id, ?Person, ?Activity, ?Room, ?Schedule) is nondet.
%   A scheduled task: Person is to do Activity (an atom, e.g.
%   medication) in Room, on Schedule (see valid_schedule/1).
%!  task_duration(?Task, ?Minutes) is nondet.
%   How long Task takes (default 15 minutes).
%!  task_priority(?Task, ?Priority) is nondet.
%   An integer; of tasks due at once, the higher is served first
%   (default 0).
%!  task_reminder(?Task, ?Minutes) is nondet.
%   How long before its start Task is already due (default 0).

%!  valid_schedule(@Schedule) is semidet.
%
%   Schedule is one of the forms above, with a valid date and clock time.

valid_schedule(at(date(Y, M, D), Time)) :-
    integer(Y), integer(M), integer(D),
    between(1, 12, M), between(1, 31, D),
    clock(Time).
valid_schedule(daily(Time)) :-
    clock(Time).
valid_schedule(weekly(Days, Time)) :-
    is_list(Days), Days \== [],
    forall(member(Day, Days), week_day(Day, _)),
    clock(Time).
valid_schedule(every(Minutes)) :-
    integer(Minutes), Minutes > 0.

clock(H:M) :- integer(H), integer(M), between(0, 23, H), between(0, 59, M).

week_day(mon, 1). week_day(tue, 2). week_day(wed, 3). week_day(thu, 4).
week_day(fri, 5). week_day(sat, 6). week_day(sun, 7).

%!  timezone(?Zone) is semidet.
%   The house's time zone, an IANA name ('Europe/Berlin'): tasks' dates
%   and clock times are local to it (zone:house_zone/1).
%!  week_day(?Name, ?Number) is nondet.
%   Day names of weekly/2 schedules; 1 is Monday (day_of_the_week/2).

week_day(mon, 1). week_day(tue, 2). week_day(wed, 3). week_day(thu, 4).
week_day(fri, 5). week_day(sat, 6). week_day(sun, 7).

%!  fact_type(?Type) is nondet.
%
%   The argument types fact_schema/2 uses: `node` (an atom naming a
%   node), `direction` (north, south, east or west), `cost` (a number
%   > 0), `metres` (a finite number), `positive_metres`, `radians` (a
%   finite number), `polygon` (a list of >= 3 point(X, Y)), `shape`
%   (circle(X, Y, R) with R > 0, or polygon(Points)), `id` (an atom) and
%   `name` (an atom or a string), `path` (a file name, an atom or a
%   string, relative to the facts file), `schedule` (valid_schedule/1),
%   `minutes` (a number > 0), `integer` and `zone` (an IANA time zone
%   name the tz database knows, zone:valid_zone/1).

fact_type(node).
fact_type(direction).
fact_type(cost).
fact_type(metres).
fact_type(positive_metres).
fact_type(radians).
fact_type(polygon).
fact_type(shape).
fact_type(id).
fact_type(name).
fact_type(path).
fact_type(schedule).
fact_type(minutes).
fact_type(integer).
fact_type(zone).

%!  fact_schema(?Head, ?Doc) is nondet.
%
%   Head is a fact a caretaker may write, with each argument replaced by
%   its type (see fact_type/1). Doc says what it means.

fact_schema(room(node),       "a room").
fact_schema(door(node),       "a door").
fact_schema(interior(node),   "a junction inside a room").
fact_schema(cross(node),      "a junction outside any room").
fact_schema(connection(node, node, direction, cost),
            "an edge, written once, usable both ways").
fact_schema(closed(node),     "a door that is closed at start").
fact_schema(waypoint(node, metres, metres, radians),
            "the metric pose of a node, map frame").
fact_schema(region(node, polygon), "the floor polygon of a room").
fact_schema(door_width(node, positive_metres), "the clear width of a doorway").
fact_schema(hazard(id, id, node, shape), "a static hazard in a room").
fact_schema(person(id, name), "a person the robot serves").
fact_schema(default_room(id, node), "where a person usually is").
fact_schema(map(path), "the occupancy map (ROS map_server YAML), relative to this file").
fact_schema(task(id, id, id, node, schedule), "a scheduled task of a person in a room").
fact_schema(task_duration(id, minutes), "how long a task takes").
fact_schema(task_priority(id, integer), "of tasks due at once, the higher first").
fact_schema(task_reminder(id, minutes), "how long before its start a task is due").
fact_schema(timezone(zone), "the house's time zone, an IANA name such as 'Europe/Berlin': tasks' times are local to it (default: the machine's)").
