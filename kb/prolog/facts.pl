:- module(facts,
          [ load_house/2,               % +Files, -Diagnostics
            check_house/3,              % +Files, -Facts, -Diagnostics
            house_limits/1              % -Limits
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).
:- use_module(library(readutil)).
:- use_module(house).
:- use_module(topology).
:- use_module(house_check).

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

% Facts located as fact(Term, File, Line, Column).
read_file_facts(File, Located, Diags) :-
    must_be(atomic, File),
    house_limits(Limits),
    (   \+ exists_file(File)
    ->  Located = [],
        Diags = [diagnostic(File, 0, 0, error, no_file,
                            "cannot read the file: it does not exist")]
    ;   size_file(File, Bytes),
        Bytes > Limits.max_bytes
    ->  Located = [],
        format(string(M), "file is ~D bytes, over the limit of ~D; \c
                           split the house into several files",
               [Bytes, Limits.max_bytes]),
        Diags = [diagnostic(File, 1, 1, error, file_too_large, M)]
    ;   catch(read_file_to_string(File, Text, [encoding(utf8)]), E, true),
        (   nonvar(E)
        ->  message_to_string(E, M),
            Located = [],
            Diags = [diagnostic(File, 0, 0, error, unreadable, M)]
        ;   read_text_facts(File, Text, Limits, Located, Diags)
        )
    ).

read_text_facts(File, Text, Limits, Located, Diags) :-
    '$scan_limits'(Text, limits(Limits.max_digits, Limits.max_name,
                                Limits.max_tokens, 20), Problems),
    (   Problems \== []
    ->  Located = [],
        maplist(limit_diagnostic(File), Problems, Diags)
    ;   setup_call_cleanup(
            open_string(Text, In),
            read_terms(In, File, Text, Limits.max_diagnostics, Located, Diags),
            close(In))
    ).

limit_diagnostic(File, problem(Line, Col, Code, Message),
                 diagnostic(File, Line, Col, error, Code, Message)).

read_terms(In, File, Text, MaxDiags, Located, Diags) :-
    read_terms(In, r(File, Text, MaxDiags), pos(0, 1, 0), Located, [], 0, Diags0),
    reverse(Diags0, Diags).

%   Pos0 = pos(Offset, Line, LineStart) is where the previous term began:
%   line numbers are found by scanning only the text between two terms,
%   so a file is scanned once, however many terms it holds.
read_terms(In, R, Pos0, Located, Acc, N, Diags) :-
    R = r(File, Text, MaxDiags),
    (   N >= MaxDiags
    ->  Located = [],
        Diags = [diagnostic(File, 0, 0, error, too_many_errors,
                            "too many errors; fix these and check again")|Acc]
    ;   catch(read_term(In, Term,
                        [ subterm_positions(TermPos),
                          variable_names(Vars),
                          syntax_errors(error),
                          module(facts_syntax),
                          backquoted_string(false)
                        ]),
              Error, true),
        (   nonvar(Error)
        ->  read_error_diagnostic(File, Text, Pos0, Pos1, Error, D),
            N1 is N + 1,
            (   \+ stream_at_end(In)
            ->  read_terms(In, R, Pos1, Located, [D|Acc], N1, Diags)
            ;   Located = [],
                Diags = [D|Acc]
            )
        ;   Term == end_of_file
        ->  Located = [],
            Diags = Acc
        ;   term_start(TermPos, Start),
            advance(Text, Start, Pos0, Pos1),
            pos_line_col(Pos1, Line, Col),
            check_clause(Term, Vars, TermPos, Text, File, Pos1, Result),
            (   Result = ok(Fact0)
            ->  resolve_paths(Fact0, File, Fact),
                Located = [fact(Fact, File, Line, Col)|Rest],
                Acc1 = Acc, N1 = N
            ;   Result = warning(D)
            ->  Located = Rest,
                Acc1 = [D|Acc], N1 = N
            ;   Result = error(D),
                Located = Rest,
                Acc1 = [D|Acc], N1 is N + 1
            ),
            read_terms(In, R, Pos1, Rest, Acc1, N1, Diags)
        )
    ).

%   advance(+Text, +Offset, +Pos0, -Pos): Pos describes Offset, which is
%   at or after the offset of Pos0.
advance(Text, Offset, pos(O0, L0, LS0), pos(Offset, L, LS)) :-
    (   Offset =< O0
    ->  L = L0, LS = LS0
    ;   Len is Offset - O0,
        sub_string(Text, O0, Len, _, Between),
        split_string(Between, "\n", "", Parts),
        length(Parts, K),
        L is L0 + K - 1,
        (   K =:= 1
        ->  LS = LS0
        ;   last(Parts, LastPart),
            string_length(LastPart, LL),
            LS is Offset - LL
        )
    ).

pos_line_col(pos(Offset, Line, LineStart), Line, Col) :-
    Col is Offset - LineStart + 1.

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

stream_at_end(In) :-
    at_end_of_stream(In).

term_start(Pos, Start) :-
    arg(1, Pos, Start),
    integer(Start),
    !.
term_start(_, 0).

% SWI-Prolog gives no position for an unclosed block comment: point at
% the first /* after the previous term.
read_error_diagnostic(File, Text, Pos0, Pos,
                      error(syntax_error(end_of_file_in_block_comment), _),
                      diagnostic(File, Line, Col, error, syntax,
                                 "syntax error: a /* comment is not closed with */")) :-
    Pos0 = pos(O0, _, _),
    sub_string(Text, B, _, _, "/*"), B >= O0,
    !,
    advance(Text, B, Pos0, Pos),
    pos_line_col(Pos, Line, Col).
read_error_diagnostic(File, Text, Pos0, Pos,
                      error(syntax_error(What), stream(_, _, _, CharNo)),
                      diagnostic(File, Line, Col, error, syntax, Message)) :-
    integer(CharNo),
    !,
    advance(Text, CharNo, Pos0, Pos),   % columns from the character offset,
    pos_line_col(Pos, Line, Col),       % as for terms (SWI's LinePos is off by one)
    syntax_message(What, Message).
read_error_diagnostic(File, _, Pos, Pos, Error, diagnostic(File, 0, 0, error, syntax, M)) :-
    message_to_string(Error, M).

syntax_message(What, Message) :-
    (   syntax_hint(What, Hint)
    ->  true
    ;   Hint = "check the brackets, quotes and commas of this fact"
    ),
    (   atom(What) -> atomic_list_concat(Words, '_', What),
                      atomic_list_concat(Words, ' ', Text)
    ;   term_string(What, Text)
    ),
    format(string(Message), "syntax error: ~w; ~w", [Text, Hint]).

syntax_hint(operator_expected,
            "a fact ends with a full stop and its arguments are separated by commas").
syntax_hint(end_of_clause_expected, "end each fact with a full stop").
syntax_hint(cannot_start_term, "check for a missing argument or an extra comma").
syntax_hint(end_of_file, "the last fact has no full stop").
syntax_hint(end_of_file_in_quoted(_), "a quote is not closed").
syntax_hint(illegal_number, "write numbers as digits, e.g. 100 or 2.5").

message_to_string(Error, String) :-
    message_to_codes(Error, Codes),
    string_codes(String, Codes).

message_to_codes(Term, Codes) :-
    '$messages':translate_message(Term, Lines, []),
    with_output_to(codes(Codes), print_message_lines(current_output, '', Lines)).

%   check_clause(+Term, +Vars, +TermPos, +Text, +File, +Pos, -Result)
%   Pos is the pos/3 of the clause start (see advance/4).
%   Result is ok(Fact), warning(Diag) or error(Diag).
check_clause(Term, Vars, TermPos, Text, File, Pos, Result) :-
    pos_line_col(Pos, Line, Col),
    check_clause_(Term, Vars, TermPos, Text, File, Pos, Line, Col, Result).

check_clause_((:- Directive), _, _, _, File, _, Line, Col, Result) :-
    !,
    (   harmless_declaration(Directive)
    ->  Result = warning(diagnostic(File, Line, Col, warning, declaration,
                 "this declaration is not needed in a facts file and is ignored"))
    ;   Result = error(diagnostic(File, Line, Col, error, directive,
                 "directives are not allowed: a facts file is data and nothing in it is run; remove this line"))
    ).
check_clause_((?- _), _, _, _, File, _, Line, Col,
             error(diagnostic(File, Line, Col, error, directive,
                   "queries are not allowed: a facts file is data and nothing in it is run; remove this line"))) :- !.
check_clause_((_ :- _), _, _, _, File, _, Line, Col,
             error(diagnostic(File, Line, Col, error, rule,
                   "rules are not allowed in a facts file: write facts only, such as room(kitchen)."))) :- !.
check_clause_((_ --> _), _, _, _, File, _, Line, Col,
             error(diagnostic(File, Line, Col, error, rule,
                   "grammar rules are not allowed in a facts file: write facts only"))) :- !.
check_clause_(Term, Vars, Pos, Text, File, ClausePos, Line, Col, Result) :-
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
    ->  check_args(Term, Schema, Pos, Text, File, ClausePos, Line, Col, Result)
    ;   functor(Term, Name, Arity),
        unknown_predicate_message(Name, Arity, M),
        Result = error(diagnostic(File, Line, Col, error, unknown_predicate, M))
    ).

harmless_declaration(Directive) :-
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

check_args(Term, Schema, Pos, Text, File, ClausePos, Line, Col, Result) :-
    Term =.. [Name|Args],
    Schema =.. [_|Types],
    length(Args, Arity),
    numlist(1, Arity, Ns),
    (   member(N, Ns),
        nth1(N, Args, Arg),
        nth1(N, Types, Type),
        \+ valid_arg(Type, Arg)
    ->  arg_position(Pos, N, Text, ClausePos, Line, Col, ALine, ACol),
        type_message(Type, Name/Arity, N, Arg, M),
        Result = error(diagnostic(File, ALine, ACol, error, type, M))
    ;   Result = ok(Term)
    ).

valid_arg(node, X)      :- atom(X), X \== [].
valid_arg(id, X)        :- atom(X), X \== [].
valid_arg(name, X)      :- ( atom(X), X \== [] ; string(X) ).
valid_arg(path, X)      :- ( atom(X), X \== [] ; string(X), X \== "" ).
valid_arg(schedule, X)  :- valid_schedule(X).
valid_arg(minutes, X)   :- finite(X), X > 0.
valid_arg(integer, X)   :- integer(X).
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
type_description(path, "a file name such as 'maps/house.yaml', relative to this file").
type_description(schedule, "a schedule: at(date(2026,12,13), 9:00), daily(9:00), weekly([mon,thu], 9:00) or every(30)").
type_description(minutes, "a number of minutes greater than 0").
type_description(integer, "an integer").
type_description(metres, "a number of metres").
type_description(positive_metres, "a number of metres greater than 0").
type_description(radians, "an angle in radians").
type_description(polygon, "a list of at least 3 point(X, Y), in metres").
type_description(shape, "circle(X, Y, Radius) or polygon([point(X, Y), ...]), in metres").

arg_position(term_position(_,_,_,_,ArgsPos), N, Text, ClausePos, _, _, Line, Col) :-
    nth1(N, ArgsPos, APos),
    term_start(APos, Start),
    !,
    advance(Text, Start, ClausePos, Pos),
    pos_line_col(Pos, Line, Col).
arg_position(_, _, _, _, Line, Col, Line, Col).



sort_diagnostics(Diags, Sorted) :-
    map_list_to_pairs(diag_key, Diags, Keyed),
    keysort(Keyed, SortedPairs),
    pairs_values(SortedPairs, Sorted).

diag_key(diagnostic(F, L, C, _, _, _), k(F, L, C)).
