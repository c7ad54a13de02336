% A busy Sunday in the thesis house: the script's own tasks, not the house's.
% Medication and a video call are due at 09:00 together (priority decides and
% says why); Ana moves while the robot goes to her; a spill in the corridor
% must be avoided, and the corridor cannot be bypassed, so the robot waits
% until it is cleared; the tea is missed while the robot is busy.
title("busy Sunday").
start(date(2026, 12, 13), 8:58).
robot(pose(4.5, 0.2, 0.0)).             % in the corridor, between waypoints
speed(0.6).
turn_rate(1.5).
run_for(30).

task(medication, ana, medication, kitchen, daily(9:00)).
task_priority(medication, 2).
task(video_call, ana, video_call, living_room, weekly([sun], 9:00)).
task_priority(video_call, 1).
task_duration(video_call, 20).
task(tea, ana, tea, kitchen, at(date(2026, 12, 13), 9:05)).
task_duration(tea, 5).

hazard_policy(obstacle, avoid).         % this morning, keep clear of everything

at(8:59,    person_seen(ana, bathroom)).
at(9:00:05, person_seen(ana, living_room)).
at(9:00:10, hazard(wet_floor, spill, corridor, circle(2.5, 0.0, 0.4))).
at(9:04,    hazard_cleared(wet_floor)).
at(9:09,    task_done(medication)).
at(9:16,    task_done(video_call)).
