% Ana is seen elsewhere while the robot goes to her, then leaves while it
% guides her: it re-plans towards her each time.
title("Ana moves").
start(date(2026, 12, 13), 12:58).
robot(kitchen).
speed(0.8).
run_for(15).
tasks(house).
at(12:58:30, person_seen(ana, bedroom)).
at(13:00:08, person_seen(ana, bathroom)).
at(13:00:20, person_seen(ana, living_room)).
at(13:10, task_done(lunch)).
