% expect: 4:1 before_start
start(date(2026, 12, 13), 8:50).
robot(kitchen). run_for(10). tasks(house).
at(8:49:59, door_closed(door_one)).
