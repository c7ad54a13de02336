% expect: 4:4 type
start(date(2026, 12, 13), 8:50).
robot(kitchen). run_for(10). tasks(house).
at(8:75, door_closed(door_one)).
