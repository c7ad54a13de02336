% expect: 4:22 type
start(date(2026, 12, 13), 8:50).
robot(kitchen). run_for(10). tasks(house).
hazard_policy(spill, walk_over).
