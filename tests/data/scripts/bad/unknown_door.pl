% expect: 5:22 unknown_name
start(date(2026, 12, 13), 8:50).
robot(kitchen). run_for(10).
tasks(house).
at(8:55, door_closed(door_onee)).
