% expect: 4:48 type
start(date(2026, 12, 13), 8:50).
robot(kitchen). run_for(10). tasks(house).
at(9:00, hazard(box, obstacle, corridor,       circle(1.0, 2.0))).
