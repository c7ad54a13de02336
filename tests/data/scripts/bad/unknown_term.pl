% expect: 3:1 unknown_term
start(date(2026, 12, 13), 8:50).
robot_pose(1.0, 2.0, 0.0).
robot(kitchen). run_for(10). tasks(house).
