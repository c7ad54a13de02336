:- use_module(hestia_tests(testing)).

% 2026-12-13 is a Sunday.
at(H, M, Stamp) :-
    date_time_stamp(date(2026, 12, 13, H, M, 0, 0, -, -), S),
    Stamp is integer(S).
at_day(D, H, M, Stamp) :-
    date_time_stamp(date(2026, 12, D, H, M, 0, 0, -, -), S),
    Stamp is integer(S).

:- begin_tests(tasks, [setup(thesis_house), cleanup((reset_doors, forget_sightings(ana)))]).

test(sunday) :-
    day_of_the_week(date(2026, 12, 13), 7).

test(due_at_start, true(memberchk(medication, Ts))) :-
    at(9, 0, Now), findall(T, due_task(Now, T), Ts).

test(due_within_reminder, true(memberchk(medication, Ts))) :-
    at(8, 56, Now), findall(T, due_task(Now, T), Ts).

test(not_due_before_reminder, fail) :-
    at(8, 54, Now), due_task(Now, medication).

test(not_due_after_duration, fail) :-
    at(9, 16, Now), due_task(Now, medication).

test(walk_due_during_its_half_hour, true(due_task(Now, walk))) :-
    at(11, 29, Now).

test(weekly_only_on_its_day, fail) :-
    at_day(14, 9, 0, Monday), due_task(Monday, video_call).

test(conflict_by_priority, Chosen-Deferred == medication-video_call) :-
    at(9, 0, Now), task_conflict(Now, Chosen, Deferred, Why),
    assertion(sub_string(Why, _, _, _, "priority 2")).

test(preference_explained, Why == "video_call has priority 1, over lunch's 0") :-
    at(9, 0, Now), task_preference(Now, video_call, lunch, Why).

test(preference_fails_the_other_way, fail) :-
    at(9, 0, Now), task_preference(Now, video_call, medication, _).

test(preference_same_priority_by_start, Why == "same priority; walk started first") :-
    at(11, 10, Now), task_preference(Now, walk, lunch, Why).

test(due_tasks_ordered, Ts == [medication, video_call]) :-
    at(9, 1, Now), due_tasks(Now, Ts).

test(next_task_morning, T-Start == medication-S) :-
    at(7, 0, Now), next_task(ana, Now, T, Start), at(9, 0, S).

test(next_task_after_lunch_is_tomorrows_medication, T-Start == medication-S) :-
    at(14, 0, Now), next_task(ana, Now, T, Start), at_day(14, 9, 0, S).

test(next_task_noon, T == lunch) :-
    at(12, 0, Now), next_task(ana, Now, T).

test(every_minutes) :-
    load_test_house("room(a). person(p, 'P'). task(t, p, drink, a, every(30)).
                     waypoint(a, 0, 0, 0)."),
    at(10, 10, Now),
    once(task_occurrence(t, Now, S)),
    at(10, 0, Expected),
    assertion(S =:= Expected),
    thesis_house.

test(plan_from_default_room, [Where-Cost1-Cost2 == living_room-500-600]) :-
    forget_sightings(ana),
    task_plan(medication, bedroom, plan(medication, person_at(Where, default),
                                        route(_, _, _, Cost1), route(_, _, _, Cost2))).

test(plan_from_last_sighting, [Where == bathroom, cleanup(forget_sightings(ana))]) :-
    see_person(ana, bathroom, 100),
    task_plan(medication, bedroom, plan(_, person_at(Where, seen(100)), _, route(_, _, _, 400))).

test(plan_unreachable_names_doors, [Plan == unreachable(medication, guide, [door_one]), cleanup(reset_doors)]) :-
    forget_sightings(ana),
    set_door_state(door_one, closed),
    task_plan(medication, bedroom, Plan).

test(plan_unknown_task, error(existence_error(task, nap))) :-
    task_plan(nap, kitchen, _).

:- end_tests(tasks).

% The thesis house in Europe/Berlin: the daily 09:00 medication stays at
% 09:00 local across the 2026 changes (29 March, 25 October), so its UTC
% start moves by an hour.
berlin :- thesis_house, assertz(house:timezone('Europe/Berlin')).
no_zone :- retractall(house:timezone(_)).
utc(Y, M, D, H, Min, S) :-
    date_time_stamp(date(Y, M, D, H, Min, 0, 0, 'UTC', -), S0),
    S is integer(S0).
medication_start(Y, M, D, Text) :-
    utc(Y, M, D, 0, 30, Now),                 % 01:30 or 02:30 local: before 09:00
    task_window(medication, Now, Start, _),
    format_time(atom(Text), '%FT%TZ', Start, posix).

:- begin_tests(tasks_time_zone, [setup(berlin), cleanup(no_zone)]).

test(winter_before_march, T == '2026-03-28T08:00:00Z') :- medication_start(2026, 3, 28, T).
test(summer_on_march_change, T == '2026-03-29T07:00:00Z') :- medication_start(2026, 3, 29, T).
test(summer_before_october, T == '2026-10-24T07:00:00Z') :- medication_start(2026, 10, 24, T).
test(winter_on_october_change, T == '2026-10-25T08:00:00Z') :- medication_start(2026, 10, 25, T).
test(due_at_local_nine_in_summer, true(memberchk(medication, Ts))) :-
    utc(2026, 7, 1, 7, 0, Now), due_tasks(Now, Ts).
test(not_due_at_utc_nine_in_summer, fail) :-
    utc(2026, 7, 1, 9, 0, Now), due_task(Now, medication).
% Sunday 13 December 2026 in Berlin: the weekly call is at 09:00 CET.
test(weekly_local, Start == S) :-
    utc(2026, 12, 13, 7, 0, Now), utc(2026, 12, 13, 8, 0, S),
    task_window(video_call, Now, Start, _).
% After 23:00 UTC it is already the next day in Berlin.
test(local_day_after_utc_midnight, T == '2026-07-02T07:00:00Z') :-
    utc(2026, 7, 1, 23, 30, Now),
    task_window(medication, Now, Start, _),
    format_time(atom(T), '%FT%TZ', Start, posix).

:- end_tests(tasks_time_zone).

:- begin_tests(tasks_check).

codes_of(Text, Codes) :-
    setup_call_cleanup(tmp_file_stream(text, F, Out), write(Out, Text), close(Out)),
    call_cleanup(check_house([F], _, Ds), delete_file(F)),
    findall(C, ( member(diagnostic(_, _, _, _, C, _), Ds), C \== no_waypoint ), Codes).

test(bad_schedule, Codes == [type]) :-
    codes_of("room(a). person(p, 'P'). task(t, p, x, a, daily(25:00)).\n", Codes).

test(unknown_person_and_room, Codes == [unknown_person, unknown_node]) :-
    codes_of("room(a). task(t, q, x, b, daily(9:00)).\n", Codes).

test(option_for_unknown_task, Codes == [unknown_task]) :-
    codes_of("room(a). person(p, 'P'). task(t, p, x, a, daily(9:00)). task_priority(u, 1).\n", Codes).

test(priority_must_be_integer, Codes == [type]) :-
    codes_of("room(a). person(p, 'P'). task(t, p, x, a, daily(9:00)). task_priority(t, high).\n", Codes).

:- end_tests(tasks_check).
