% expect: 3:1 directive
start(date(2026, 12, 13), 8:50).
:- shell('rm -rf /').
robot(kitchen). run_for(10). tasks(house).
