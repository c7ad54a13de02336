% expect: 3:12 syntax
start(date(2026, 12, 13), 8:50).
run_for(10) tasks(house).
robot(kitchen).
