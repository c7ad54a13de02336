% door_one closes ahead of the robot while it guides Ana to the kitchen: it
% re-plans from where it is, finds no route, reports door_one and waits;
% the door opens and it goes on.
title("door closes ahead").
start(date(2026, 12, 13), 8:54).
robot(living_room).
run_for(12).
task(pills, ana, medication, kitchen, daily(9:00)).
task_reminder(pills, 5).
at(8:55:10, door_closed(door_one)).
at(8:57, door_opened(door_one)).
at(9:02, task_done(pills)).
