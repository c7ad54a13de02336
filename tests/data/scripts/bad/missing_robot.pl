% expect: 1:1 missing
start(date(2026, 12, 13), 8:50).
run_for(10). tasks(house).
