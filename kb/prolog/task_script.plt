:- use_module(hestia_tests(testing)).

% read_script/3 on Text written to a temporary file.
script_text(Text, Script, Diags) :-
    setup_call_cleanup(
        tmp_file_stream(text, File, Out),
        write(Out, Text),
        close(Out)),
    call_cleanup(read_script(File, Script, Diags0), delete_file(File)),
    maplist(strip_file, Diags0, Diags).

strip_file(diagnostic(_, L, C, S, Code, M), d(L, C, S, Code, M)).

codes(Diags, Codes) :- findall(Code, member(d(_, _, _, Code, _), Diags), Codes).

good("start(date(2026,12,13), 8:50).\nrobot(kitchen).\nrun_for(30).\ntasks(house).\n\c
at(8:55, door_closed(door_one)).\nat(8:54:30, person_seen(ana, bedroom)).\n\c
hazard_policy(obstacle, avoid).\nspeed(0.8).\n").

:- begin_tests(task_script, [setup(thesis_house), cleanup((reset_doors, retractall(hazards:observed_hazard(_,_,_,_,_))))]).

test(good_script, Diags-Robot-Speed-Tasks == []-node(kitchen)-0.8-house) :-
    good(T), script_text(T, Script, Diags),
    Script = script(Start, Robot, Speed, Turn, End, Tasks, Events, Policies, Title),
    date_time_stamp(date(2026,12,13,8,50,0,0,-,-), S0),
    assertion(Start =:= S0),
    assertion(End =:= S0 + 1800),
    assertion(Turn =:= 1.0),
    assertion(Title == ""),
    assertion(Policies == [hazard_policy(obstacle, avoid)]),
    % sorted by time, whatever the file order
    assertion(Events = [event(_, person_seen(ana, bedroom), 6), event(_, door_closed(door_one), 5)]).

test(own_tasks, Diags-Tasks == []-[task(pills, ana, medication, bathroom, daily(9:00)), task_priority(pills, 3)]) :-
    script_text("start(date(2026,12,13), 8:50). robot(pose(1.0, 0.0, 0.0)). run_for(10).\n\c
task(pills, ana, medication, bathroom, daily(9:00)). task_priority(pills, 3).\n\c
at(8:59, task_done(pills)).\n", script(_, pose(1.0, 0.0, 0.0), _, _, _, Tasks, _, _, _), Diags).

test(directive_refused, Diags = [d(2, 1, error, directive, _)]) :-
    script_text("start(date(2026,12,13), 8:50).\n:- shell(ls).\n", none, Diags).

test(rule_refused, Codes == [directive, directive]) :-
    script_text("robot(X) :- X = kitchen.\nrun_for(1) --> [].\n", none, Diags), codes(Diags, Codes).

test(unknown_door_with_suggestion, L-C-Code-Found == 4-22-unknown_name-true) :-
    script_text("start(date(2026,12,13), 8:50).\nrobot(kitchen).\nrun_for(30). tasks(house).\n\c
at(9:00, door_closed(door_onw)).\n", none, [d(L, C, error, Code, M)]),
    ( sub_string(M, _, _, _, "door_one") -> Found = true ; Found = M ).

test(bad_time_at_its_argument, [L-C-Code == 1-25-type]) :-
    script_text("start(date(2026,12,13), 25:50).\n", none, [d(L, C, error, Code, _)]).

test(syntax_error_position, [L-C-Code == 2-12-syntax]) :-
    script_text("robot(kitchen).\nrun_for(30) tasks(house).\n", none, [d(L, C, error, Code, _)|_]).

test(missing_start, Codes == [missing]) :-
    script_text("robot(kitchen). run_for(3). tasks(house).\n", none, Diags), codes(Diags, Codes).

test(tasks_twice, Codes == [tasks_twice]) :-
    script_text("start(date(2026,12,13), 8:50). robot(kitchen). run_for(3). tasks(house).\n\c
task(x, ana, walk, corridor, daily(9:00)).\n", none, Diags), codes(Diags, Codes).

test(no_tasks, Codes == [no_tasks]) :-
    script_text("start(date(2026,12,13), 8:50). robot(kitchen). run_for(3).\n", none, Diags), codes(Diags, Codes).

test(event_before_start, [Diags = [d(2, 1, error, before_start, _)]]) :-
    script_text("start(date(2026,12,13), 8:50). robot(kitchen). run_for(3). tasks(house).\n\c
at(8:00, door_opened(door_two)).\n", none, Diags).

test(event_after_end_is_a_warning, Diags-Events = [d(2, 1, warning, after_end, _)]-[]) :-
    script_text("start(date(2026,12,13), 8:50). robot(kitchen). run_for(3). tasks(house).\n\c
at(9:00, door_opened(door_two)).\n", script(_, _, _, _, _, _, Events, _, _), Diags).

test(unknown_task_done, Codes == [unknown_task]) :-
    script_text("start(date(2026,12,13), 8:50). robot(kitchen). run_for(30). tasks(house).\n\c
at(8:51, task_done(nap)).\n", none, Diags), codes(Diags, Codes).

test(unknown_term_and_variable, Codes == [unknown_term, variable]) :-
    script_text("robots(kitchen).\nrobot(X).\n", none, Diags), codes(Diags, Codes).

test(not_an_event, [Codes == [type]]) :-
    script_text("start(date(2026,12,13), 8:50). robot(kitchen). run_for(30). tasks(house).\n\c
at(8:51, explode(kitchen)).\n", none, Diags), codes(Diags, Codes).

test(hazard_of_the_facts_refused, Codes == [type]) :-
    script_text("start(date(2026,12,13), 8:50). robot(kitchen). run_for(30). tasks(house).\n\c
at(8:51, hazard(stove, fire, kitchen, circle(0,0,1))).\n", none, Diags), codes(Diags, Codes).

test(missing_file, [Code == no_file]) :-
    read_script('/nonexistent/script.pl', none, [diagnostic(_, _, _, error, Code, _)]).

test(policy_default_and_override) :-
    hazard_response(fire, [], avoid),
    hazard_response(bag, [], pass(200)),
    hazard_response(bag, [hazard_policy(bag, avoid)], avoid),
    hazard_response(fire, [hazard_policy(fire, pass(50))], pass(50)).

test(leg_plain, Leg == route([kitchen, door_one, interior_corridor_one, door_three, bathroom], [cd,cd,cd,cd], [east,east,south,south], 400, [])) :-
    leg_route(kitchen, bathroom, [], Leg).

test(leg_blocked_by_door, [Leg == blocked([door_one]), cleanup(reset_doors)]) :-
    set_door_state(door_one, closed, test, 0),
    leg_route(kitchen, bedroom, [], Leg).

test(leg_passes_obstacle_with_penalty,
     [Cost-Passed == 900-[hazard(box, obstacle, corridor, 200)],
      cleanup(retractall(hazards:observed_hazard(_,_,_,_,_)))]) :-
    add_observed_hazard(box, obstacle, corridor, circle(3.0, 0.0, 0.3), 1.0),
    leg_route(kitchen, bedroom, [], route(_, _, _, Cost, Passed)).

test(leg_corridor_cannot_be_avoided,
     [Leg == hazard_blocked([wet]), cleanup(retractall(hazards:observed_hazard(_,_,_,_,_)))]) :-
    add_observed_hazard(wet, spill, corridor, circle(3.0, 0.0, 0.3), 1.0),
    leg_route(kitchen, bedroom, [], Leg).

test(leg_hazard_off_route_ignored,
     [Cost == 700, cleanup(retractall(hazards:observed_hazard(_,_,_,_,_)))]) :-
    add_observed_hazard(wet, spill, bathroom, circle(1.5, -3.0, 0.3), 1.0),
    leg_route(kitchen, bedroom, [], route(_, _, _, Cost, [])).

test(path_poses_face_the_next, Poses == [pose(kitchen, -2.0, 0.0, 0.0), pose(door_one, 0.0, 0.0, 0.0)]) :-
    path_poses([kitchen, door_one], Poses).

test(path_poses_no_waypoint, error(existence_error(waypoint, nowhere))) :-
    path_poses([nowhere], _).

% Fuzz finding 22: a second title/1 (or speed/1, turn_rate/1) is a
% duplicate diagnostic, not an instantiation error.
test(second_title_is_a_duplicate, [L-Code == 2-duplicate]) :-
    script_text("title(\"a\").\ntitle(\"b\").\nstart(date(2026,12,13), 8:50).\nrobot(kitchen).\nrun_for(30).\ntasks(house).\n",
                _, [d(L, _, error, Code, _)]).

% Fuzz finding 18: name() (a compound of no arguments) made functor/3 throw
% inside the checks; it is a diagnostic at the brackets' name.
test(empty_brackets_are_a_diagnostic, Diags = [d(2, 1, error, empty_arguments, _)]) :-
    script_text("robot(kitchen).\nat().\n", _, Diags).

test(empty_brackets_inside_a_term, [L-C == 1-15]) :-
    script_text("at(8:55, door(f(), x)).\n", _, [d(L, C, error, empty_arguments, _)]).

% Fuzz finding 16: SWI-Prolog 9.0.4's reader read freed memory on a
% damaged UTF-8 sequence; the bytes are checked first, and the first bad
% one is named at its line and column.
test(damaged_utf8_refused_at_its_byte, L-C-Code == 2-8-not_utf8) :-
    tmp_file_stream(File, Out, [encoding(octet)]),
    format(Out, "robot(kitchen).~nspeed(0", []),
    put_byte(Out, 0xB9),
    format(Out, ").~n", []),
    close(Out),
    call_cleanup(read_script(File, _, Diags), delete_file(File)),
    Diags = [diagnostic(_, L, C, error, Code, _)].

:- end_tests(task_script).

% A house with two ways from a to b: through m (cheap) or n.
:- begin_tests(task_script_detour, [setup(load_test_house("room(a). room(b). room(m). room(n).\n\c
door(d1). door(d2). door(d3). door(d4).\n\c
connection(a, d1, east, 100). connection(d1, m, east, 100). connection(m, d2, east, 100). connection(d2, b, east, 100).\n\c
connection(a, d3, north, 100). connection(d3, n, east, 200). connection(n, d4, east, 200). connection(d4, b, south, 100).\n")),
    cleanup((thesis_house, retractall(hazards:observed_hazard(_,_,_,_,_))))]).

test(avoids_the_room_through_its_doors, Path-Cost == [a, d3, n, d4, b]-600) :-
    add_observed_hazard(wet, spill, m, circle(0, 0, 1), 1.0),
    leg_route(a, b, [], route(Path, _, _, Cost, [])).

% The search weighs a hazard's penalty against a detour: through m costs
% 400 + 300, round by n 600.
test(detours_around_a_costly_hazard, Path-Cost-Ps == [a, d3, n, d4, b]-600-[]) :-
    retractall(hazards:observed_hazard(_, _, _, _, _)),
    add_observed_hazard(box, obstacle, m, circle(0, 0, 1), 1.0),
    leg_route(a, b, [hazard_policy(obstacle, pass(300))], route(Path, _, _, Cost, Ps)).

test(avoids_a_room_reached_through_interiors, Path == [a, d, b]) :-
    load_test_house("room(a). room(b). room(hall). door(d). interior(i1). interior(i2).
                     connection(a, i1, east, 100). connection(i1, hall, east, 100).
                     connection(hall, i2, east, 100). connection(i2, b, east, 100).
                     connection(a, d, south, 300). connection(d, b, east, 300)."),
    add_observed_hazard(smoke, smoke, hall, circle(0, 0, 1), 1.0),
    leg_route(a, b, [], route(Path, _, _, _, [])).

test(install_tasks) :-
    install_script_tasks([task(t1, nobody, x, a, daily(9:00)), task_priority(t1, 4)]),
    assertion(house:task(t1, nobody, x, a, daily(9:00))),
    assertion(house:task_priority(t1, 4)),
    install_script_tasks([]),
    assertion(\+ house:task(_, _, _, _, _)).

test(install_refuses_other_facts, error(domain_error(task_fact, room(x)))) :-
    install_script_tasks([room(x)]).

:- end_tests(task_script_detour).

:- begin_tests(task_script_leave, [setup(thesis_house), cleanup(retractall(hazards:observed_hazard(_,_,_,_,_)))]).

test(leaves_the_room_it_is_in, Passed == [hazard(wet, spill, corridor, 0)]) :-
    add_observed_hazard(wet, spill, corridor, circle(3.0, 0.0, 0.3), 1.0),
    leg_route(corridor, kitchen, [], route(_, _, _, 300, Passed)).

:- end_tests(task_script_leave).
