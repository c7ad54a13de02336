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

% node/1 is the console's list of names to complete.
test(node_reexported, [true(memberchk(door_one, Nodes))]) :-
    findall(N, api:node(N), Nodes),
    \+ api:node(nowhere).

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

% --- goal text lives in kb/src/api.cpp alone ----------------------------------
%
% No other C++ of kb/src or controller/ spells a goal of the rules: no
% string literal holds a module-qualified call, and no Engine
% first/query/holds/assertz/retract is called (its argument could be
% built from a literal anywhere), except on the lines of the allow-list
% below. The reader is tests/kb/prolog/cpp_goals.pl.

:- use_module(hestia_tests(cpp_goals)).

% allowed(File, LineText, Why): calls on a line of File (relative to the
% source root) that has LineText (literals emptied) are not goal text of
% the rules. Keep this list short; every entry must still match a line.
allowed('controller/app/console/console.cpp', "engine().query(text, {}, limits)",
        "the goal a person typed at the console, run as typed (api.hpp: typed goals go through Engine::query)").
allowed('controller/app/shared/answers.cpp', "e.query(goal, {}, limits)",
        "the goal a person gives `hestia query GOAL` or POST /api/v1/query, run as given (run_query)").

:- begin_tests(api_goal_text).

test(no_goal_text_outside_api_cpp, Found == []) :-
    source_root(Root),
    findall(Site, ( goal_site(Root, File, Site),
                    \+ site_allowed(File, Site, _) ),
            Found0),
    maplist(site_text, Found0, Found).

test(allow_list_not_stale, Stale == []) :-
    source_root(Root),
    findall(File-Text, ( allowed(File, Text, _),
                         \+ ( goal_site(Root, File, Site), site_allowed(File, Site, Text) ) ),
            Stale).

% The reader finds what it is for (a plant in a string, not in a file).
test(plant_found, [true(Sites = [literal(2, "findall(D, house:door(D), Ds)"), call(2, first, _)])]) :-
    cpp_goal_sites("// e.first(\"house:door(D)\") in a comment\nauto s = e.first(\"findall(D, house:door(D), Ds)\");",
                   Sites).

test(plant_in_variable_found, [true(Sites = [call(2, holds, _)])]) :-
    cpp_goal_sites("const char* g = \"door(D)\";\nkb.engine() -> holds (g, b);", Sites).

test(not_goal_text, Sites == []) :-
    cpp_goal_sites("/* e.first(\"a:b(c)\") */ kb::api::door_state(e, d); int n = 10'000; char q = '\"';\nstd::string u = \"http://x\"; auto p = x.first;",
                   Sites).

test(raw_literal, Sites == [literal(1, "api:route(F)")]) :-
    cpp_goal_sites("auto g = R\"x(api:route(F))x\";", Sites).

:- end_tests(api_goal_text).

% The source tree: api.pl is kb/prolog/api.pl in it.
source_root(Root) :-
    module_property(api, file(File)),
    file_directory_name(File, Rules),
    directory_file_path(Rules, '../..', Root0),
    absolute_file_name(Root0, Root, [file_type(directory)]).

% Site is a goal site in File (relative to Root), a file of kb/src other
% than api.cpp or any of controller/.
goal_site(Root, File, Site) :-
    member(Dir, ['kb/src', controller]),
    directory_file_path(Root, Dir, Abs),
    cpp_files(Abs, Paths),
    member(Path, Paths),
    atom_concat(Root, '/', Prefix),
    atom_concat(Prefix, File, Path),
    File \== 'kb/src/api.cpp',
    read_file_to_string(Path, Text, []),
    cpp_goal_sites(Text, Sites),
    member(Site0, Sites),
    Site = File-Site0.

site_allowed(File, File-Site, Text) :-
    allowed(File, Text, _),
    (   Site = call(_, _, Line) ; Site = literal(_, Line) ),
    sub_string(Line, _, _, _, Text),
    !.

site_text(File-literal(L, S), T) :-
    format(string(T), "~w:~w: goal text in a string literal (put it in kb/src/api.cpp): ~w", [File, L, S]).
site_text(File-call(L, M, Line), T) :-
    split_string(Line, "", " \t", [Code]),
    format(string(T), "~w:~w: Engine::~w called outside kb/src/api.cpp (use kb::api): ~w", [File, L, M, Code]).
