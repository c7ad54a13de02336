:- module(facts,
          [ load_house/2,               % +Files, -Diagnostics
            check_house/3,              % +Files, -Facts, -Diagnostics
            house_limits/1              % -Limits
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).
:- use_module(house).
:- use_module(topology).
:- use_module(house_check).
:- use_module(source_text).

/** <module> Safe loading of caretaker facts files

A facts file is data. It is read term by term with read_term/3 and
nothing in it is ever called: directives, rules and unknown predicates
are errors at their line. Every problem in every file is reported, not
only the first, and loading is all or nothing: when any file has an
error, the facts already loaded stay in force.

Hostile input fails fast: before a file is parsed, a scanner in C++
(`facts:'$scan_limits'/3`, registered by the embedding program) checks
its size, the length of its numbers and names and the number of tokens
in each clause (which bounds nesting depth) against house_limits/1, because SWI-Prolog's reader cannot be
stopped inside a huge integer.

A diagnostic is a term
diagnostic(File, Line, Column, Severity, Code, Message): Severity is
`error` or `warning`, Code a short atom naming the check, Message a
string that says what to do.

```
?- load_house(['facts/thesis_house.pl'], Diagnostics).
Diagnostics = [].
```
*/

%!  house_limits(-Limits) is det.
%
%   Limits is a dict of the caps applied to each facts file before it is
%   parsed: max_bytes (file size), max_digits (of a number), max_name
%   (characters in a name or quoted atom), max_tokens (in one clause,
%   which also bounds its nesting depth) and
%   max_diagnostics (reported per file before giving up).

house_limits(_{ max_bytes: 16777216,
                max_digits: 32,
                max_name: 1024,
                max_tokens: 4096,
                max_diagnostics: 200 }).

%!  load_house(+Files, -Diagnostics) is det.
%
%   Check Files and, if none has an error, replace all house facts with
%   theirs in one transaction. Diagnostics lists every error and
%   warning, in file order. When it holds an error, the house facts are
%   unchanged.

load_house(Files, Diagnostics) :-
    check_house(Files, Facts, Diagnostics),
    (   memberchk(diagnostic(_,_,_,error,_,_), Diagnostics)
    ->  true
    ;   transaction(replace_house(Facts))
    ).

replace_house(Facts) :-
    forall(fact_schema(Head, _),
           ( functor(Head, Name, Arity),
             functor(Generic, Name, Arity),
             retractall(house:Generic) )),
    forall(member(Fact, Facts), assertz(house:Fact)).

%!  check_house(+Files, -Facts, -Diagnostics) is det.
%
%   Read and check Files without changing anything. Facts is the list of
%   valid facts, duplicates removed, in file order.

check_house(Files, Facts, Diagnostics) :-
    must_be(list, Files),
    maplist(read_file_facts, Files, Located, FileDiags),
    append(Located, AllLocated),
    append(FileDiags, Diags0),
    house_diagnostics(AllLocated, Facts, Diags1),
    append(Diags0, Diags1, Diags2),
    sort_diagnostics(Diags2, Diagnostics).

% Facts located as fact(Term, File, Line, Column). A task script (which
% also ends in .pl, and may sit in the house's folder) is skipped with a
% note: its terms would all be unknown predicates.
read_file_facts(File, Located, Diags) :-
    house_limits(Limits),
    read_source(File, fact_clause, [limits(Limits), noun(fact), unit_hint(facts:unit_hint),
                                    too_large("split the house into several files")],
                Located0, Diags0),
    (   memberchk(diagnostic(_, _, _, error, unknown_predicate, _), Diags0),
        task_script_file(File, Limits)
    ->  Located = [],
        format(string(M), "a task script, not house facts; skipped \u2014 run it with `hestia run ~w`",
               [File]),
        Diags = [diagnostic(File, 0, 0, note, task_script, M)]
    ;   Located = Located0,
        Diags = Diags0
    ).

%   task_script_file(+File, +Limits): File holds a term that only task
%   scripts have (start/2, run_for/1, at/2, ...) and none that only house
%   facts have (room/1, connection/4, ...). task_script:script_schema/2
%   is called, not imported: task_script loads this module.
task_script_file(File, Limits) :-
    read_source(File, term_indicator, [limits(Limits)], PIs0, _),
    sort(PIs0, PIs),
    member(PI, PIs), script_only(PI),
    !,
    \+ ( member(PI2, PIs), house_only(PI2) ).

term_indicator(Term, _, _, _, Result) :-
    (   callable(Term), Term \= (_ :- _), Term \= (:- _)
    ->  functor(Term, Name, Arity),
        Result = ok(Name/Arity)
    ;   Result = ok
    ).

script_only(Name/Arity) :-
    functor(H, Name, Arity),
    task_script:script_schema(H, _),
    \+ fact_schema(H, _).

house_only(Name/Arity) :-
    functor(H, Name, Arity),
    fact_schema(H, _),
    \+ task_script:script_schema(H, _).

%   unit_hint(+Name, +ArgN, -Hint): what to say about a unit written after
%   a number in argument ArgN of Name(...) (source_text:read_source/5).
unit_hint(Name, ArgN, Hint) :-
    (   memberchk(Name/ArgN, [point/1, point/2, circle/1, circle/2, circle/3])
    ->  Type = metres
    ;   fact_schema(H, _),
        functor(H, Name, Arity),
        Arity >= ArgN,
        arg(ArgN, H, Type)
    ->  true
    ),
    type_unit(Type, Hint).

type_unit(cost, "costs are plain numbers").
type_unit(metres, "lengths are plain numbers in metres").
type_unit(positive_metres, "lengths are plain numbers in metres").
type_unit(radians, "angles are plain numbers in radians").
type_unit(minutes, "durations are plain numbers of minutes").
type_unit(integer, "write a plain integer").

% The read_source/5 check of one clause of a facts file.
fact_clause(Term, Vars, TermPos, Loc, Result) :-
    Loc = loc(File, _, _),
    check_clause(Term, Vars, TermPos, Loc, Result0),
    located(Result0, Loc, File, Result).

% A fact checked is located where its clause starts. Facts joined by a
% comma were located on their own (fact/4 is no fact a house can have).
located(ok(Fact0), Loc, File, ok(Located)) :-
    !,
    (   Fact0 = fact(_, _, _, _)
    ->  Located = Fact0
    ;   resolve_paths(Fact0, File, Fact),
        loc_line_col(Loc, Line, Col),
        Located = fact(Fact, File, Line, Col)
    ).
located(all(Results0), Loc, File, all(Results)) :-
    !,
    maplist(located_in(Loc, File), Results0, Results).
located(Result, _, _, Result).

located_in(Loc, File, Result0, Result) :-
    located(Result0, Loc, File, Result).

% A map/1 path is relative to the facts file that names it.
resolve_paths(map(Path), File, map(Abs)) :-
    !,
    file_directory_name(File, Dir),
    atom_string(PathAtom, Path),
    (   is_absolute_file_name(PathAtom)
    ->  Abs = PathAtom
    ;   directory_file_path(Dir, PathAtom, Abs0),
        absolute_file_name(Abs0, Abs)
    ).
resolve_paths(Fact, _, Fact).

%   check_clause(+Term, +Vars, +TermPos, +Loc, -Result)
%   Loc locates the clause (source_text:loc_line_col/3).
%   Result is ok(Fact), warning(Diag) or error(Diag).
check_clause(Term, Vars, TermPos, Loc, Result) :-
    loc_line_col(Loc, Line, Col),
    Loc = loc(File, _, _),
    check_clause_(Term, Vars, TermPos, Loc, File, Line, Col, Result).

check_clause_((:- Directive), _, _, _, File, Line, Col, Result) :-
    !,
    (   harmless_declaration(Directive)
    ->  Result = warning(diagnostic(File, Line, Col, warning, declaration,
                 "this declaration is not needed in a facts file and is ignored"))
    ;   Result = error(diagnostic(File, Line, Col, error, directive,
                 "directives are not allowed: a facts file is data and nothing in it is run; remove this line"))
    ).
check_clause_((?- _), _, _, _, File, Line, Col,
             error(diagnostic(File, Line, Col, error, directive,
                   "queries are not allowed: a facts file is data and nothing in it is run; remove this line"))) :- !.
check_clause_((A, B), Vars, term_position(_, _, CF, _, [PA, PB]), Loc, File, _, _, all(Results)) :-
    !,
    subterm_line_col(Loc, CF-CF, Line, Col),
    Comma = error(diagnostic(File, Line, Col, error, syntax,
                             "syntax error: a comma ends this fact: end each fact with a full stop")),
    conjunct_result(A, Vars, PA, Loc, RA),
    conjunct_result(B, Vars, PB, Loc, RB),
    Results = [RA, Comma, RB].
check_clause_((_ :- _), _, _, _, File, Line, Col,
             error(diagnostic(File, Line, Col, error, rule,
                   "rules are not allowed in a facts file: write facts only, such as room(kitchen)."))) :- !.
check_clause_((_ --> _), _, _, _, File, Line, Col,
             error(diagnostic(File, Line, Col, error, rule,
                   "grammar rules are not allowed in a facts file: write facts only"))) :- !.
check_clause_(Term, Vars, Pos, Loc, File, Line, Col, Result) :-
    (   \+ callable(Term)
    ->  format(string(M), "~q is not a fact: write a fact such as room(kitchen).", [Term]),
        Result = error(diagnostic(File, Line, Col, error, not_a_fact, M))
    ;   Vars = [Name=_|_]
    ->  format(string(M), "facts cannot hold variables, found ~w: write a name in lower case, or quote it as '~w'", [Name, Name]),
        Result = error(diagnostic(File, Line, Col, error, variable, M))
    ;   \+ ground(Term)                 % only anonymous variables, `_`
    ->  Result = error(diagnostic(File, Line, Col, error, variable,
                       "facts cannot hold variables, found _: write the name of what is meant"))
    ;   functor(Term, Name, Arity),
        functor(Schema, Name, Arity),
        fact_schema(Schema, _)
    ->  check_args(Term, Schema, Pos, Loc, File, Result)
    ;   functor(Term, Name, Arity),
        unknown_predicate_message(Name, Arity, M),
        Result = error(diagnostic(File, Line, Col, error, unknown_predicate, M))
    ).

% Each fact joined by a comma is checked on its own, where it starts.
conjunct_result(Term, Vars0, Pos, Loc0, Result) :-
    subterm_loc(Loc0, Pos, Loc),
    term_variables(Term, Vs),
    include(var_in(Vs), Vars0, Vars),
    fact_clause(Term, Vars, Pos, Loc, Result).

var_in(Vs, _=V) :- member(W, Vs), W == V, !.

harmless_declaration(Directive) :-
    compound(Directive),                % `:- X.` is a directive too, and not harmless
    Directive =.. [Decl, Spec],
    memberchk(Decl, [dynamic, discontiguous]),
    comma_list(Spec, PIs),
    forall(member(PI, PIs),
           ( PI = Name/Arity, atom(Name), integer(Arity),
             functor(H, Name, Arity), fact_schema(H, _) )).

comma_list(Var, [Var]) :- var(Var), !.
comma_list((A, B), L) :- !, comma_list(A, LA), comma_list(B, LB), append(LA, LB, L).
comma_list(A, [A]).

unknown_predicate_message(Name, Arity, Message) :-
    findall(N/A, ( fact_schema(H, _), functor(H, N, A) ), Known),
    (   memberchk(Name/Other, Known)
    ->  format(string(Message), "~w/~w is not a fact predicate, but ~w/~w is: check the number of arguments",
               [Name, Arity, Name, Other])
    ;   findall(D-(N/A), ( member(N/A, Known), name_distance(Name, N, D), D =< 2 ), Close),
        keysort(Close, [_-Best|_])
    ->  format(string(Message), "unknown fact predicate ~w/~w; did you mean ~w?", [Name, Arity, Best])
    ;   maplist(term_to_atom, Known, KnownAtoms),
        atomic_list_concat(KnownAtoms, ', ', KnownText),
        format(string(Message), "unknown fact predicate ~w/~w; the known ones are ~w",
               [Name, Arity, KnownText])
    ).

name_distance(A, B, D) :-
    closest_by_distance(A, [B], D).

closest_by_distance(A, [B], D) :-
    atom_codes(A, AC), atom_codes(B, BC),
    topology:edit_distance(AC, BC, D).

check_args(Term, Schema, Pos, Loc, File, Result) :-
    Term =.. [Name|Args],
    Schema =.. [_|Types],
    length(Args, Arity),
    numlist(1, Arity, Ns),
    (   member(N, Ns),
        nth1(N, Args, Arg),
        nth1(N, Types, Type),
        \+ valid_arg(Type, Arg)
    ->  arg_line_col(Loc, Pos, N, ALine, ACol),
        type_message(Type, Name/Arity, N, Arg, M),
        Result = error(diagnostic(File, ALine, ACol, error, type, M))
    ;   range_problem(Term, N, Code, M)
    ->  arg_line_col(Loc, Pos, N, ALine, ACol),   % kept: no "has no waypoint" after it
        Result = all([ok(Term), error(diagnostic(File, ALine, ACol, error, Code, M))])
    ;   Result = ok(Term)
    ).

%   range_problem(+Fact, -N, -Code, -Message): argument N of a well-typed
%   Fact is out of its range. A yaw beyond a full turn either way is
%   almost surely in degrees.
range_problem(waypoint(_, _, _, Yaw), 4, yaw_range, M) :-
    abs(Yaw) > 2 * pi,
    format(string(M), "yaw ~w is outside [-2\u03c0, 2\u03c0]: yaws are radians, not degrees", [Yaw]).

valid_arg(node, X)      :- atom(X), X \== [].
valid_arg(id, X)        :- atom(X), X \== [].
valid_arg(name, X)      :- ( atom(X), X \== [] ; string(X) ).
valid_arg(path, X)      :- ( atom(X), X \== [] ; string(X), X \== "" ),
                           \+ sub_atom(X, _, _, _, '\0\').    % no file name holds a NUL
valid_arg(schedule, X)  :- valid_schedule(X).
valid_arg(minutes, X)   :- finite(X), X > 0.
valid_arg(integer, X)   :- integer(X).
valid_arg(zone, X)      :- zone:valid_zone(X).
valid_arg(direction, X) :- atom(X), direction(X).
valid_arg(cost, X)      :- finite(X), X > 0.
valid_arg(metres, X)    :- finite(X).
valid_arg(radians, X)   :- finite(X).
valid_arg(positive_metres, X) :- finite(X), X > 0.
valid_arg(polygon, X)   :- polygon(X).
valid_arg(shape, circle(X, Y, R)) :- finite(X), finite(Y), finite(R), R > 0.
valid_arg(shape, polygon(Ps)) :- polygon(Ps).

finite(X) :- number(X), X =:= X, abs(X) =\= inf.    % X =:= X rejects NaN

polygon(Ps) :-
    is_list(Ps),
    length(Ps, N), N >= 3,
    forall(member(P, Ps), ( P = point(X, Y), finite(X), finite(Y) )).

type_message(Type, PI, N, Arg, M) :-
    type_description(Type, What),
    format(string(M), "argument ~w of ~w must be ~w, not ~q", [N, PI, What, Arg]).

type_description(node, "a node name (an atom such as kitchen)").
type_description(direction, "north, south, east or west").
type_description(cost, "a cost, a number greater than 0").
type_description(id, "a name (an atom such as ana)").
type_description(name, "a name, an atom or a string such as \"Ana\"").
type_description(path, "a file name such as 'maps/house.yaml', relative to this file (with no NUL character)").
type_description(schedule, "a schedule: at(date(2026,12,13), 9:00), daily(9:00), weekly([mon,thu], 9:00) or every(30)").
type_description(minutes, "a number of minutes greater than 0").
type_description(integer, "an integer").
type_description(zone, "an IANA time zone name the tz database knows, such as 'Europe/Berlin' or 'UTC' (the names under /usr/share/zoneinfo; `timedatectl list-timezones` lists them)").
type_description(metres, "a number of metres").
type_description(positive_metres, "a number of metres greater than 0").
type_description(radians, "an angle in radians").
type_description(polygon, "a list of at least 3 point(X, Y), in metres").
type_description(shape, "circle(X, Y, Radius) or polygon([point(X, Y), ...]), in metres").

