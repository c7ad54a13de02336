% expect: 4:1 duplicate
start(date(2026, 12, 13), 8:50).
robot(kitchen). run_for(10). tasks(house).
start(date(2026, 12, 13), 9:50).
