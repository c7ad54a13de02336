% expect: 4:22 unknown_name
start(date(2026, 12, 13), 8:50).
robot(kitchen). run_for(10). tasks(house).
at(8:51, person_seen(anna, kitchen)).
