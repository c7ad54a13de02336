:- use_module(hestia_tests(testing)).
:- use_module(library(readutil)).

:- begin_tests(api, [setup(thesis_house), cleanup(clear_robot_state)]).

test(every_export_defined, Undefined == []) :-
    module_property(api, exports(PIs)),
    findall(PI, ( member(PI, PIs), PI = N/A, functor(H, N, A),
                  \+ predicate_property(api:H, defined) ),
            Undefined).

test(every_export_documented, Undocumented == []) :-
    module_property(api, file(File)),
    read_file_to_string(File, Text, []),
    module_property(api, exports(PIs)),
    findall(N/A, ( member(N/A, PIs), \+ documented(Text, N, A) ), Undocumented).

% A %! comment in api.pl or in the module api re-exports it from.
documented(Text, N, _) :-
    format(string(S), "%!  ~w(", [N]),
    sub_string(Text, _, _, _, S),
    !.
documented(Text, N, 0) :-
    format(string(S), "%!  ~w is", [N]),
    sub_string(Text, _, _, _, S),
    !.
documented(_, N, A) :-
    functor(H, N, A),
    predicate_property(api:H, imported_from(M)),
    module_property(M, file(F)),
    read_file_to_string(F, T, []),
    (   format(string(S), "%!  ~w(", [N]) ; format(string(S), "%!  ~w is", [N]) ),
    sub_string(T, _, _, _, S),
    !.

% The C++ side's goals (kb/src/*.cpp) name only exports of api.
test(cpp_calls_only_api_exports, Unknown == []) :-
    module_property(api, file(File)),
    file_directory_name(File, Rules),
    directory_file_path(Rules, '../src', Src),
    directory_files(Src, Fs),
    findall(M:N, ( member(F, Fs), file_name_extension(_, cpp, F),
                   directory_file_path(Src, F, P),
                   read_file_to_string(P, T, []),
                   qualified_call(T, M, N),
                   \+ api_export(M, N) ),
            Unknown0),
    sort(Unknown0, Unknown).

% Text has Module:Name( with lower-case names, as goal text writes a
% qualified call (C++'s a::b( has an empty name on one side).
qualified_call(Text, M, N) :-
    split_string(Text, "\n", "", Lines),
    member(Line, Lines),
    once(sub_string(Line, _, _, _, ":")),
    string_codes(Line, Cs),
    append(Before, [0':|After], Cs),
    name_codes_after(After, NCs, [0'(|_]),
    NCs \== [],
    reverse(Before, RBefore),
    name_codes_after(RBefore, RMCs, _),
    RMCs \== [],
    reverse(RMCs, MCs),
    atom_codes(M, MCs),
    atom_codes(N, NCs).

name_codes_after([C|Cs], [C|Ns], Rest) :-
    ( code_type(C, lower) ; C == 0'_ ),
    !,
    name_codes_after(Cs, Ns, Rest).
name_codes_after(Rest, [], Rest).

api_export(api, N) :-
    module_property(api, exports(PIs)),
    memberchk(N/_, PIs).

test(suggestions_door, Names == [door_one]) :-
    suggestions(door, door_on, Names).

test(suggestions_node, [true(memberchk(kitchen, Names))]) :-
    suggestions(node, kitchn, Names).

test(suggestions_person, Names == [ana]) :-
    suggestions(person, anna, Names).

test(suggestions_bad_kind, error(domain_error(name_kind, planet))) :-
    suggestions(planet, x, _).

test(shape_term, Shape == circle(4.0, 0.2, 0.3)) :-
    shape_term("circle(4.0, 0.2, 0.3)", Shape).

test(shape_term_variables, error(instantiation_error)) :-
    shape_term("circle(X, 0.2, 0.3)", _).

test(shape_term_syntax, error(syntax_error(_))) :-
    shape_term("circle(4.0,", _).

test(declared_person) :-
    declared_person(ana).

test(enrolled_person_not_declared, fail) :-
    enroll_person(zoe, "Zoe"),
    declared_person(zoe).

test(task_window, [true(E - S =:= 15 * 60)]) :-
    date_time_stamp(date(2026, 12, 13, 8, 0, 0, 0, -, -), Now),
    task_window(medication, Now, S, E).

:- end_tests(api).
