% expect: 5:1 unknown_task
start(date(2026, 12, 13), 8:50).
robot(kitchen). run_for(10).
task(pills, ana, medication, kitchen, daily(9:00)).
at(8:55, task_done(medication)).
