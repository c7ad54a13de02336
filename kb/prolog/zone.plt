:- use_module(hestia_tests(testing)).

% Europe/Berlin changes on 2026-03-29 (02:00 CET -> 03:00 CEST) and on
% 2026-10-25 (03:00 CEST -> 02:00 CET).
local(Y, M, D, H, Min, L) :-
    date_time_stamp(date(Y, M, D, H, Min, 0, 0, -, -), L0),
    L is integer(L0).
utc_text(S, T) :-
    format_time(atom(T), '%FT%TZ', S, posix).

:- begin_tests(zone).

test(winter_offset, Off == 3600) :-
    local(2026, 3, 28, 12, 0, S), utc_offset('Europe/Berlin', S, Off).
test(summer_offset, Off == 7200) :-
    local(2026, 3, 30, 12, 0, S), utc_offset('Europe/Berlin', S, Off).
test(nine_before_march_change, T == '2026-03-28T08:00:00Z') :-
    local(2026, 3, 28, 9, 0, L), local_to_utc('Europe/Berlin', L, S), utc_text(S, T).
test(nine_on_march_change, T == '2026-03-29T07:00:00Z') :-
    local(2026, 3, 29, 9, 0, L), local_to_utc('Europe/Berlin', L, S), utc_text(S, T).
test(nine_on_october_change, T == '2026-10-25T08:00:00Z') :-
    local(2026, 10, 25, 9, 0, L), local_to_utc('Europe/Berlin', L, S), utc_text(S, T).
test(nine_before_october_change, T == '2026-10-24T07:00:00Z') :-
    local(2026, 10, 24, 9, 0, L), local_to_utc('Europe/Berlin', L, S), utc_text(S, T).
test(in_the_spring_gap, T == '2026-03-29T01:30:00Z') :-   % 02:30 does not exist: 03:30 CEST
    local(2026, 3, 29, 2, 30, L), local_to_utc('Europe/Berlin', L, S), utc_text(S, T).
test(in_the_autumn_fold_the_first, T == '2026-10-25T00:30:00Z') :-  % 02:30 CEST, not CET
    local(2026, 10, 25, 2, 30, L), local_to_utc('Europe/Berlin', L, S), utc_text(S, T).
test(local_date_after_midnight, D == date(2026, 7, 2)) :-   % 23:30 UTC is 01:30 in Berlin
    date_time_stamp(date(2026, 7, 1, 23, 30, 0, 0, 'UTC', -), S),
    local_date('Europe/Berlin', S, D).
test(valid) :- valid_zone('Europe/Berlin'), valid_zone('UTC').
test(invalid, fail) :- valid_zone('Europe/Berln').
test(not_an_atom, fail) :- valid_zone(42).
test(unknown_zone, error(existence_error(time_zone, 'Mars/Olympus'))) :-
    utc_offset('Mars/Olympus', 0, _).
test(machine_zone_default) :-
    house_zone(Z), valid_zone(Z).

:- end_tests(zone).
