% expect: 4:30 unknown_name
start(date(2026, 12, 13), 8:50).
robot(kitchen). run_for(10).
task(pills, ana, medication, attic, daily(9:00)).
