% A busy Sunday in the thesis house: the scried while the robot is busy.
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

hazard_policy(obstacle, avoid).         % this morningbusy Sunday in the thesis house: the scried while the robot is busy.
title("busy Sunday").
start(date(2026, 12, 13), 8:58).
robot(pose(4.5, 0.2, 0.0)).             % in the corrido))).
at(9:04,    hazard_cleared(wet__call)).
