% expect: 5:1 tasks_twice
start(date(2026, 12, 13), 8:50).
robot(kitchen). run_for(10).
tasks(house).
task(pills, ana, medication, kitchen, daily(9:00)).
