% expect: 4:7 type
start(date(2026, 12, 13), 8:50).
robot(kitchen). run_for(10). tasks(house).
speed(-1).
