:- use_module(hestia_tests(testing)).
:- use_module(house_test_messages).

:- begin_tests(house_test_messages, [setup(thesis_house)]).

test(unknown_name_as_the_cli_words_it, Text == "unknown node 'bathrom'") :-
    error_text(error(existence_error(node, bathrom), _), Text).

test(bad_door_state, [true(sub_string(Text, _, _, _, "write open, closed or unknown"))]) :-
    error_text(error(domain_error(door_state, ajar), _), Text).

test(not_an_error_term, [true(sub_string(Text, _, _, _, "not an error(Formal, Context) term"))]) :-
    error_text(oops, Text).

test(database_change_not_allowed, [true(sub_string(M, _, _, _, "assertz/1 changes the knowledge base"))]) :-
    unsafe_message(error(permission_error(modify, database, assertz(x)), _), M).

test(unknown_predicate_suggestion, [true(sub_string(M, _, _, _, "did you mean route/"))]) :-
    unsafe_message(error(existence_error(procedure, rout/3), _), M).

test(long_values_shortened, [true(sub_string(T, _, _, _, "characters)"))]) :-
    length(Cs, 1000), maplist(=(0'a), Cs), atom_codes(A, Cs),
    value_text(A, T).

test(bindings_text, Text == "X = 1, Y = a") :-
    bindings_text(['X'=1, 'Y'=a], Text).

:- end_tests(house_test_messages).
