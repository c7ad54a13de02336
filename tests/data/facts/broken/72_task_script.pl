% a task script saved in the facts folder: skipped with a note, not read as facts
title("a morning").
start(date(2026, 12, 13), 8:50).
robot(kitchen).
run_for(30).
tasks(house).
at(9:01, door_closed(kitchen_door)).
