% A morning in the thesis house (facts/thesis_house.pl): what `hestia demo` plays.
% Ana takes her medication in the kitchen at 09:00 (the house's task, with a
% 5-minute reminder); she is in the bedroom. door_one closes behind the robot
% on its way to her, so the way back is blocked until someone opens it; a
% laundry basket turns up in the corridor while they walk.
title("thesis house, morning medication").
start(date(2026, 12, 13), 8:50).
robot(kitchen).                         % the robot's dock; pose from waypoint/4
speed(0.5).                             % m/s
run_for(20).                            % minutes
tasks(house).                           % serve the house's task/5 facts

at(8:52,    person_seen(ana, bedroom)).
at(8:55:20, door_closed(door_one)).
at(8:58,    door_opened(door_one)).
at(8:58:12, hazard(basket, obstacle, corridor, circle(3.0, 0.3, 0.3))).
at(9:03,    task_done(medication)).
at(9:08,    task_done(video_call)).      % Sunday: the house's weekly call comes next
