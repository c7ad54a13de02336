:- use_module(hestia_tests(testing)).
:- use_module(library(readutil)).

%   check_text(+Text, -Diags): check Text as a facts file; nothing loaded.
check_text(Text, Diags) :-
    setup_call_cleanup(
        tmp_file_stream(text, File, Out),
        write(Out, Text),
        close(Out)),
    call_cleanup(check_house([File], _, Diags0), delete_file(File)),
    exclude(whole_house_warning, Diags0, Diags1),
    maplist(strip_file, Diags1, Diags).

% These tests use tiny houses without poses; house_check.plt tests these.
whole_house_warning(diagnostic(_, _, _, warning, Code, _)) :-
    memberchk(Code, [no_waypoint, unreachable]).

strip_file(diagnostic(_, L, C, S, Code, _), d(L, C, S, Code)).

codes(Text, Codes) :-
    check_text(Text, Diags),
    findall(Code, member(d(_, _, _, Code), Diags), Codes).

facts_of(Text, Facts) :-
    setup_call_cleanup(tmp_file_stream(text, F, Out), write(Out, Text), close(Out)),
    call_cleanup(check_house([F], Facts, _), delete_file(F)).

message_of(Text, Code, Msg) :-
    setup_call_cleanup(tmp_file_stream(text, F, Out), write(Out, Text), close(Out)),
    call_cleanup(check_house([F], _, Ds), delete_file(F)),
    member(diagnostic(_, _, _, _, Code, Msg), Ds), !.

:- begin_tests(facts, [setup(thesis_house)]).

test(thesis_house_clean, Diags == []) :-
    current_prolog_flag(hestia_default_house, F),
    check_house([F], _, Diags).

test(thesis_house_fact_count, N == 57) :-
    current_prolog_flag(hestia_default_house, F),
    check_house([F], Facts, _),
    length(Facts, N).

test(syntax_error_position, Diags == [d(2, 8, error, syntax)]) :-
    check_text("room(a).\nroom(b) room(c).\nroom(d).\n", Diags).

test(continues_after_syntax_error, Codes == [syntax, unknown_predicate]) :-
    codes("room(a.\nrom(b).\n", Codes).

test(directive_rejected, Codes == [directive]) :-
    codes(":- initialization(shell('touch /tmp/hestia_pwned')).\nroom(a).\n", Codes).

test(directive_not_run) :-
    tmp_file(pwned, Marker),
    format(string(T), ":- shell('touch ~w').~n:- initialization(shell('touch ~w')).~n", [Marker, Marker]),
    check_text(T, _),
    assertion(\+ exists_file(Marker)).

% Fuzz finding 24: a variable directive reached =../2 unbound.
test(variable_directive_rejected, Codes == [directive, directive]) :-
    codes(":- X.\n:- dynamic X.\nroom(a).\n", Codes).

% Fuzz finding 25: a map file name holding a NUL reached is_absolute_file_name/1.
test(map_path_with_nul_is_a_type_error, Codes == [type]) :-
    codes("map('maps/a\\0\\b.yaml').\n", Codes).

test(rule_rejected, Codes == [rule]) :-
    codes("room(X) :- shell(ls).\n", Codes).

test(query_rejected, Codes == [directive]) :-
    codes("?- halt.\n", Codes).

test(dynamic_declaration_warned, Diags == [d(1, 1, warning, declaration)]) :-
    check_text(":- dynamic cross/1, closed/1.\nroom(a).\n", Diags).

test(unknown_predicate_suggestion, true(sub_string(M, _, _, _, "connection/4"))) :-
    message_of("conection(a, b, east, 1).\n", unknown_predicate, M).

test(unknown_predicate_far_from_all, true(sub_string(M, _, _, _, "the known ones are"))) :-
    message_of("furniture(sofa, a).\n", unknown_predicate, M).

test(anonymous_variable, Codes == [variable]) :-
    codes("room(a). room(b).\nconnection(a, _, north, 1).\n", Codes).

test(unclosed_block_comment, Diags == [d(2, 1, error, syntax)]) :-
    check_text("room(a).\n/* a comment\nroom(b).\n", Diags).

test(wrong_arity, true(sub_string(M, _, _, _, "room/1"))) :-
    message_of("room(a, b).\n", unknown_predicate, M).

test(variable_rejected, Codes == [variable]) :-
    codes("room(X).\n", Codes).

test(bad_direction_at_argument, Diags == [d(2, 18, error, type)]) :-
    check_text("room(a). room(b).\nconnection(a, b, up, 1).\n", Diags).

test(non_positive_cost, Codes == [type, type]) :-
    codes("room(a). room(b).\nconnection(a, b, east, 0).\nconnection(a, b, west, -5).\n", Codes).

test(cost_not_number, Codes == [type]) :-
    codes("room(a). room(b).\nconnection(a, b, east, far).\n", Codes).

test(unknown_node_suggestion, true(sub_string(M, _, _, _, "kitchen"))) :-
    message_of("room(kitchen). door(d).\nconnection(kitchn, d, east, 1).\n", unknown_node, M).

test(two_types, Codes == [two_types]) :-
    codes("room(a). door(a).\n", Codes).

test(duplicate_warning, Diags == [d(2, 1, warning, duplicate)]) :-
    check_text("room(a).\nroom(a).\n", Diags).

test(closed_not_a_door, Codes == [wrong_type]) :-
    codes("room(a).\nclosed(a).\n", Codes).

test(self_loop, Codes == [self_loop]) :-
    codes("room(a).\nconnection(a, a, east, 1).\n", Codes).

test(every_error_reported, N == 4) :-
    codes("rom(a).\nroom(b) :- true.\n:- halt.\nroom(X).\n", Codes),
    length(Codes, N).

test(missing_file, Codes == [no_file]) :-
    check_house(['/nonexistent/house.pl'], _, Ds),
    findall(C, member(diagnostic(_,_,_,_,C,_), Ds), Codes).

test(huge_integer_refused, Codes == [number_too_long]) :-
    length(L, 100000), maplist(=(0'7), L), atom_codes(Digits, L),
    format(string(T), "room(a). room(b).~nconnection(a, b, east, ~w).~n", [Digits]),
    codes(T, Codes).

test(deep_term_refused, Codes == [clause_too_long]) :-
    length(L, 100000), maplist(=("f("), L), atomic_list_concat(L, Open),
    length(R, 100000), maplist(=(")"), R), atomic_list_concat(R, Close),
    format(string(T), "room(~wa~w).~n", [Open, Close]),
    codes(T, Codes).

test(long_name_refused, Codes == [name_too_long]) :-
    length(L, 5000), maplist(=(0'a), L), atom_codes(Name, L),
    format(string(T), "room(~w).~n", [Name]),
    codes(T, Codes).

% Syntax hints that fit the mistake, each at its line and column.

test(unit_after_cost, [Diags-M == [d(2, 28, error, syntax)]-"syntax error: no units: costs are plain numbers; write 300, not 300cm"]) :-
    T = "room(a). room(b).\nconnection(a, b, north, 300cm).\n",
    check_text(T, Diags), message_of(T, syntax, M).

test(unit_after_length_with_space, true(sub_string(M, _, _, _, "no units: lengths are plain numbers in metres; write 0.9, not 0.9 m"))) :-
    message_of("door(d).\ndoor_width(d, 0.9 m).\n", syntax, M).

test(unit_in_region_point, true(sub_string(M, _, _, _, "lengths are plain numbers in metres"))) :-
    message_of("room(a).\nregion(a, [point(0, 0), point(4m, 0), point(4, 3)]).\n", syntax, M).

test(hash_comment, [Diags-M == [d(2, 1, error, syntax)]-"syntax error: comments start with %, not #"]) :-
    T = "room(a).\n# the bedroom. Measured on Monday\nroom(b).\n",
    check_text(T, Diags), message_of(T, syntax, M).

test(hash_comment_skips_its_line_only, Facts == [room(a), room(b)]) :-
    facts_of("room(a). # a note, with a full stop. And more\nroom(b).\n", Facts).

test(name_with_spaces, [Diags-M == [d(1, 6, error, syntax)]-"syntax error: quote names with spaces: 'living room'"]) :-
    T = "room(living room).\n",
    check_text(T, Diags), message_of(T, syntax, M).

test(name_with_three_words, true(sub_string(M, _, _, _, "'master bed room'"))) :-
    message_of("room(a).\nroom(master bed room).\n", syntax, M).

% A missing full stop is one error where the full stop belongs; the
% clauses before and after it are still read.

test(missing_full_stop_one_error, Diags == [d(1, 8, error, syntax)]) :-
    check_text("room(a)\nroom(b).\nroom(c).\n", Diags).

test(missing_full_stop_keeps_both_clauses, Facts == [room(a), room(b), room(c)]) :-
    facts_of("room(a)\nroom(b).\nroom(c).\n", Facts).

test(missing_full_stop_before_comment, Diags == [d(2, 27, error, syntax)]) :-
    check_text("room(a).\nwaypoint(a, 1.0, 2.0, 0.0)\n% the hall\n\nroom(b).\n", Diags).

test(missing_full_stop_message, true(sub_string(M, _, _, _, "missing full stop"))) :-
    message_of("room(a)\nroom(b).\n", syntax, M).

test(missing_full_stops_each_once, Diags == [d(1, 8, error, syntax), d(2, 8, error, syntax)]) :-
    check_text("room(a)\nroom(b)\nroom(c).\n", Diags).

test(missing_full_stop_at_end, [Diags-Facts == [d(2, 8, error, syntax)]-[room(a), room(b)]]) :-
    T = "room(a).\nroom(b)\n% end\n",
    check_text(T, Diags), facts_of(T, Facts).

test(comma_for_full_stop_one_error, [Diags-Facts == [d(1, 8, error, syntax)]-[room(a), room(b)]]) :-
    T = "room(a),\nroom(b).\n",
    check_text(T, Diags), facts_of(T, Facts).

test(comma_joined_facts_each_checked, Codes == [syntax, syntax, unknown_predicate]) :-
    codes("room(a),\nroom(b),\nrom(c).\n", Codes).

% Yaws are radians: outside [-2 pi, 2 pi] they are surely degrees.

test(yaw_in_degrees, [Diags-M == [d(2, 19, error, yaw_range)]-"yaw 90 is outside [-2\u03c0, 2\u03c0]: yaws are radians, not degrees"]) :-
    T = "room(a).\nwaypoint(a, 0, 0, 90).\n",
    check_text(T, Diags), message_of(T, yaw_range, M).

test(yaw_full_turn_allowed, Diags == []) :-
    check_text("room(a). room(b).\nwaypoint(a, 0, 0, 6.283).\nwaypoint(b, 0, 1, -6.283).\n", Diags).

test(yaw_negative_degrees, Codes == [yaw_range]) :-
    codes("room(a).\nwaypoint(a, 0, 0, -180.0).\n", Codes).

% A task script is recognised and skipped with a note.

test(task_script_skipped, [Ds-Facts == [diagnostic(F, 0, 0, note, task_script, M)]-[]]) :-
    setup_call_cleanup(tmp_file_stream(text, F, Out),
                       write(Out, "start(date(2026, 12, 13), 8:50).\nrobot(kitchen).\nrun_for(30).\ntasks(house).\n"),
                       close(Out)),
    call_cleanup(check_house([F], Facts, Ds), delete_file(F)),
    format(string(M), "a task script, not house facts; skipped \u2014 run it with `hestia run ~w`", [F]).

test(facts_with_a_stray_script_term_are_facts, Codes == [unknown_predicate]) :-
    codes("room(a).\nrun_for(30).\n", Codes).

test(digits_in_comments_and_quotes_ignored, Codes == []) :-
    length(L, 200), maplist(=(0'9), L), atom_codes(D, L),
    format(string(T), "% ~w~nroom(a). /* ~w */~n", [D, D]),
    codes(T, Codes).

% A time zone the tz database does not know: an error at the argument,
% naming what is wanted and where the names are listed.
test(bad_timezone_at_argument, Diags == [d(2, 10, error, type)]) :-
    check_text("room(a).\ntimezone('Europe/Berln').\n", Diags).
test(bad_timezone_message, true(sub_string(Msg, _, _, _, "timedatectl list-timezones"))) :-
    message_of("room(a).\ntimezone('Europe/Berln').\n", type, Msg).
test(good_timezone, Diags == []) :-
    check_text("room(a).\ntimezone('Europe/Berlin').\n", Diags).
test(two_timezones, Codes == [contradiction]) :-
    codes("room(a).\ntimezone('Europe/Berlin').\ntimezone('UTC').\n", Codes0),
    sort(Codes0, Codes).

:- end_tests(facts).

:- begin_tests(facts_loading, [setup(thesis_house), cleanup(thesis_house)]).

test(bad_edit_keeps_old_facts, Cost == 700) :-
    setup_call_cleanup(tmp_file_stream(text, F, Out),
                       write(Out, "room(kitchen).\nconnection(kitchen, nowhere, east, 1).\n"),
                       close(Out)),
    call_cleanup(load_house([F], Diags), delete_file(F)),
    assertion(memberchk(diagnostic(_, 2, _, error, unknown_node, _), Diags)),
    route(kitchen, bedroom, route(_, _, _, Cost)).

test(good_load_replaces, Nodes == [a, b]) :-
    load_test_house("room(a). room(b). connection(a, b, east, 1).\n"),
    findall(N, node(N), Nodes).

test(several_files_one_house, Cost == 2) :-
    setup_call_cleanup(tmp_file_stream(text, F1, O1), write(O1, "room(a). room(b). door(d).\n"), close(O1)),
    setup_call_cleanup(tmp_file_stream(text, F2, O2),
                       write(O2, "connection(a, d, east, 1). connection(d, b, east, 1).\n"), close(O2)),
    call_cleanup(load_house([F1, F2], Diags), (delete_file(F1), delete_file(F2))),
    assertion(\+ memberchk(diagnostic(_, _, _, error, _, _), Diags)),
    route(a, b, route(_, _, _, Cost)).

:- end_tests(facts_loading).
