% expect: 3:1 variable
start(date(2026, 12, 13), 8:50).
robot(Where).
run_for(10). tasks(house).
