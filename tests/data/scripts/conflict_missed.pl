% Sunday 09:00: medication (priority 2) and the video call (priority 1) are
% due together; the rules choose medication and say why. The call is
% served next, but nobody says it is done before its time ends at 09:15, so
% it is missed; the task_done at 09:30 comes too late and changes nothing.
title("conflict and missed").
start(date(2026, 12, 13), 8:59).
robot(pose(6.0, 2.0, 1.5708)).
run_for(40).
tasks(house).
at(9:03, task_done(medication)).
at(9:30, task_done(video_call)).
