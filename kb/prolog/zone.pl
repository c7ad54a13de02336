:- module(zone,
          [ house_zone/1,               % -Zone
            valid_zone/1,               % @Zone
            utc_offset/3,               % +Zone, +Stamp, -Offset
            local_to_utc/3,             % +Zone, +Local, -Stamp
            local_date/3                % +Zone, +Stamp, -Date
          ]).
:- use_module(library(error)).
:- use_module(house).

/** <module> The house's time zone: local clock times to UTC and back

A house's tasks are written in its own local time: the caretaker's
house:timezone/1 fact (an IANA name such as 'Europe/Berlin'), else the
machine's zone (TZ, else /etc/localtime, else 'UTC'). A daily 09:00 stays
09:00 local across daylight-saving changes. The zone rules are the
system's tz database, read by the foreign predicates the hestia binary
registers ('$zone_offset'/3, '$local_to_utc'/3, '$valid_zone'/1,
'$machine_zone'/1; kb/src/time_zone.cpp).

A "local" time is a wall-clock time counted as seconds as if it were UTC
(date_time_stamp/2 of the local date and clock time).

```
?- date_time_stamp(date(2026,7,1,9,0,0,0,-,-), L),
   local_to_utc('Europe/Berlin', L, S), stamp_date_time(S, D, 'UTC').
D = date(2026, 7, 1, 7, 0, 0.0, 0, 'UTC', -).
```
*/

%!  house_zone(-Zone) is det.
%
%   Zone is the house's time zone: its timezone/1 fact, else the
%   machine's.

house_zone(Zone) :-
    (   house:timezone(Z)
    ->  Zone = Z
    ;   '$machine_zone'(Zone)
    ).

%!  valid_zone(@Zone) is semidet.
%
%   Zone is an atom that names a zone of the tz database.

valid_zone(Zone) :-
    atom(Zone),
    '$valid_zone'(Zone).

%!  utc_offset(+Zone, +Stamp, -Offset) is det.
%
%   Offset is Zone's offset from UTC in seconds at Stamp (seconds since
%   the epoch): 3600 for Europe/Berlin in winter, 7200 in summer.
%
%   @error existence_error(time_zone, Zone) for an unknown zone.

utc_offset(Zone, Stamp, Offset) :-
    must_be(number, Stamp),
    '$zone_offset'(Zone, Stamp, Offset).

%!  local_to_utc(+Zone, +Local, -Stamp) is det.
%
%   Stamp is the UTC time of the local time Local in Zone. A local time
%   the spring change skips counts with the offset before the gap (02:30
%   is 03:30 summer time); one the autumn change repeats is the first.
%
%   @error existence_error(time_zone, Zone) for an unknown zone.

local_to_utc(Zone, Local, Stamp) :-
    must_be(number, Local),
    '$local_to_utc'(Zone, Local, Stamp).

%!  local_date(+Zone, +Stamp, -Date) is det.
%
%   Date is date(Y, M, D) in Zone at Stamp.

local_date(Zone, Stamp, date(Y, M, D)) :-
    utc_offset(Zone, Stamp, Off),
    Local is Stamp + Off,
    stamp_date_time(Local, date(Y, M, D, _, _, _, _, _, _), 'UTC').

% The foreign predicates only read the tz database: safe for the
% sandboxed goals of queries and house tests (library(sandbox)).
:- multifile sandbox:safe_primitive/1.
sandbox:safe_primitive(zone:'$zone_offset'(_, _, _)).
sandbox:safe_primitive(zone:'$local_to_utc'(_, _, _)).
sandbox:safe_primitive(zone:'$valid_zone'(_)).
sandbox:safe_primitive(zone:'$machine_zone'(_)).
