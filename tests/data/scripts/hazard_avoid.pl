% A spill in the corridor, which every way from the bedroom crosses and the
% rules say to avoid: the robot re-plans, waits, and goes on once it is
% cleared. A second hazard (a bag, in the bathroom) is off the route.
title("spill in the corridor").
start(date(2026, 12, 13), 10:58).
robot(bedroom).
run_for(10).
task(walk, ana, walk, kitchen, daily(11:00)).
at(10:58:05, hazard(wet, spill, corridor, circle(2.5, 0.0, 0.4))).
at(10:58:06, hazard(bag, obstacle, bathroom, circle(1.5, -3.0, 0.3))).
at(11:01, hazard_cleared(wet)).
at(11:06, task_done(walk)).
