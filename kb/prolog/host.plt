:- use_module(hestia_tests(testing)).

:- begin_tests(host, [setup(thesis_house)]).

test(parse_goal, Names == ['To', 'R']) :-
    parse_goal("route(kitchen, To, R)", _, Bindings),
    findall(N, member(N=_, Bindings), Names).

test(syntax_error, error(syntax_error(_))) :-
    parse_goal("route(kitchen,", _, _).

test(empty_goal, error(syntax_error(empty_goal))) :-
    parse_goal("  ", _, _).

test(not_callable, error(type_error(callable, 42))) :-
    parse_goal("42", _, _).

test(huge_integer_refused, error(resource_error(query_size))) :-
    length(L, 100000), maplist(=(0'1), L), string_codes(S, L),
    parse_goal(S, _, _).

test(too_long_refused, error(resource_error(query_size))) :-
    length(L, 70000), maplist(=(0'a), L), string_codes(S, L),
    parse_goal(S, _, _).

test(message_text, true(sub_string(Text, _, _, _, "does not exist"))) :-
    message_text(error(existence_error(node, x), _), Text).

test(load_rules_rejects_warnings, error(rules_not_loaded(_, [_|_]))) :-
    setup_call_cleanup(tmp_file_stream(text, F, Out),
                       write(Out, ":- module(scratch_warn, []).\np(X) :- true.\n"),
                       close(Out)),
    call_cleanup(load_rules(F), delete_file(F)).

:- end_tests(host).
