:- module(cpp_goals,
          [ cpp_files/2,                % +Dir, -Files
            cpp_goal_sites/2,           % +Text, -Sites
            cpp_literals/2              % +Text, -Literals
          ]).
:- use_module(library(lists)).
:- use_module(library(apply)).

/** <module> Where C++ source spells goals of the rules

For api.plt's check that kb/src/api.cpp is the only C++ that spells goal
text: a rough C++ reader that knows comments, string literals (raw ones
too) and character literals (not C++14 digit separators), enough to find

  - string literals holding a module-qualified call, `house:door(`, and
  - calls of the Engine members that run goal text or change clauses
    (first, query, holds, assertz, retract) through `.` or `->`.

Not a rule module: it lives with the tests (tests/kb/prolog).

```
?- cpp_goal_sites("auto s = e.first(\"house:door(D)\"); // e.holds(\"x\")", S).
S = [literal(1, "house:door(D)"), call(1, first, "auto s = e.first(\"\"); ")].
```
*/

%!  cpp_files(+Dir, -Files) is det.
%
%   Files are the C++ sources (.cpp, .hpp, .h, .cc) under Dir, at any
%   depth, as paths that start with Dir, in standard order.

cpp_files(Dir, Files) :-
    findall(F, cpp_file(Dir, F), Files0),
    msort(Files0, Files).

cpp_file(Dir, File) :-
    directory_files(Dir, Entries),
    member(E, Entries),
    E \== '.', E \== '..',
    directory_file_path(Dir, E, Path),
    (   exists_directory(Path)
    ->  cpp_file(Path, File)
    ;   file_name_extension(_, Ext, E),
        memberchk(Ext, [cpp, hpp, h, cc]),
        File = Path
    ).

%!  cpp_goal_sites(+Text, -Sites) is det.
%
%   Sites are the places in C++ source Text that spell a goal, in order
%   of line: literal(Line, String) for a string literal with a
%   module-qualified call (lower-case `module:name(`), and call(Line,
%   Member, LineText) for a call `.Member(` or `->Member(` of an Engine
%   member that runs goal text, whatever its argument. LineText is the
%   line with comments removed and every literal emptied (`""`), as the
%   allow-list of api.plt matches it. Comments never count.

cpp_goal_sites(Text, Sites) :-
    cpp_read(Text, Skeleton, Literals),
    findall(L-literal(L, S), ( member(lit(L, S), Literals), qualified_call(S) ), Ls),
    split_string(Skeleton, "\n", "", Lines),
    findall(N-call(N, M, Line),
            ( nth1(N, Lines, Line), engine_call(Line, M) ),
            Cs),
    append(Ls, Cs, All),
    keysort(All, Sorted),
    pairs_values(Sorted, Sites).

%!  cpp_literals(+Text, -Literals) is det.
%
%   Literals are the string literals of C++ source Text, as lit(Line,
%   String) in order, String as written between the quotes (escapes not
%   decoded).

cpp_literals(Text, Literals) :-
    cpp_read(Text, _, Literals).

engine_member(first).
engine_member(query).
engine_member(holds).
engine_member(assertz).
engine_member(retract).

% Line has Member( after . or -> (spaces allowed around Member).
engine_call(Line, Member) :-
    engine_member(Member),
    sub_string(Line, B, _, A, Member),
    sub_string(Line, 0, B, _, Before),
    sub_string(Line, _, A, 0, After),
    split_string(After, "", " \t", [After1]),
    sub_string(After1, 0, 1, _, "("),
    split_string(Before, "", " \t", [Before1]),
    (   sub_string(Before1, _, 1, 0, ".")
    ;   sub_string(Before1, _, 2, 0, "->")
    ),
    !.

% S has Module:Name( with lower-case identifiers on both sides of one
% colon (C++'s a::b( has an empty name between its colons).
qualified_call(S) :-
    string_codes(S, Cs),
    append(Before, [0':|After], Cs),
    identifier_prefix(After, [_|_], [0'(|_]),
    reverse(Before, RBefore),
    identifier_prefix(RBefore, [_|_], _),
    !.

identifier_prefix([C|Cs], [C|Is], Rest) :-
    ( code_type(C, lower) ; code_type(C, digit) ; C == 0'_ ),
    !,
    identifier_prefix(Cs, Is, Rest).
identifier_prefix(Rest, [], Rest).

% --- the reader ---------------------------------------------------------------

% cpp_read(+Text, -Skeleton, -Literals): Skeleton is Text without comments
% and with every literal emptied, its line breaks kept.
cpp_read(Text, Skeleton, Literals) :-
    string_codes(Text, Cs),
    read_cpp(Cs, 0' , 1, Sk, Literals),
    string_codes(Skeleton, Sk).

read_cpp([], _, _, [], []).
read_cpp([0'/, 0'/|Cs], _, L, Sk, Ls) :-
    !,
    skip_to_eol(Cs, Rest),
    read_cpp(Rest, 0' , L, Sk, Ls).
read_cpp([0'/, 0'*|Cs], _, L, [0' |Sk], Ls) :-
    !,
    block_comment(Cs, 0, N, Rest),
    newlines(N, NLs, Sk1),
    Sk = NLs,
    L1 is L + N,
    read_cpp(Rest, 0' , L1, Sk1, Ls).
read_cpp([0'R, 0'"|Cs], Prev, L, [0'R, 0'", 0'"|Sk], [lit(L, S)|Ls]) :-
    \+ identifier_code(Prev),
    !,
    raw_literal(Cs, Body, N, Rest),
    string_codes(S, Body),
    newlines(N, NLs, Sk1),
    Sk = NLs,
    L1 is L + N,
    read_cpp(Rest, 0'", L1, Sk1, Ls).
read_cpp([0'"|Cs], _, L, [0'", 0'"|Sk], [lit(L, S)|Ls]) :-
    !,
    quoted(Cs, 0'", Body, Rest),
    string_codes(S, Body),
    read_cpp(Rest, 0'", L, Sk, Ls).
read_cpp([0''|Cs], Prev, L, [0'', 0''|Sk], Ls) :-
    \+ identifier_code(Prev),          % not a digit separator, 1'000
    !,
    quoted(Cs, 0'', _, Rest),
    read_cpp(Rest, 0'', L, Sk, Ls).
read_cpp([C|Cs], _, L, [C|Sk], Ls) :-
    (   C == 0'\n -> L1 is L + 1 ; L1 = L ),
    read_cpp(Cs, C, L1, Sk, Ls).

identifier_code(C) :-
    ( code_type(C, alnum) ; C == 0'_ ),
    !.

skip_to_eol([], []).
skip_to_eol([0'\n|Cs], [0'\n|Cs]) :- !.
skip_to_eol([_|Cs], Rest) :- skip_to_eol(Cs, Rest).

block_comment([], N, N, []).
block_comment([0'*, 0'/|Cs], N, N, Cs) :- !.
block_comment([C|Cs], N0, N, Rest) :-
    (   C == 0'\n -> N1 is N0 + 1 ; N1 = N0 ),
    block_comment(Cs, N1, N, Rest).

% The body of a literal up to its unescaped closing Quote.
quoted([], _, [], []).
quoted([Q|Cs], Q, [], Cs) :- !.
quoted([0'\\, C|Cs], Q, [0'\\, C|Bs], Rest) :- !, quoted(Cs, Q, Bs, Rest).
quoted([C|Cs], Q, [C|Bs], Rest) :- quoted(Cs, Q, Bs, Rest).

% R"delim(...)delim": Body is the text between the parentheses, N the
% line breaks in it.
raw_literal(Cs, Body, N, Rest) :-
    append(Delim, [0'(|Cs1], Cs),
    !,
    append([0')|Delim], [0'"], Close),
    (   append(Body, Tail, Cs1), append(Close, Rest, Tail)
    ->  true
    ;   Body = Cs1, Rest = []
    ),
    include(==(0'\n), Body, NLs),
    length(NLs, N).
raw_literal(Cs, [], 0, Cs).

newlines(0, Tail, Tail) :- !.
newlines(N, [0'\n|NLs], Tail) :-
    N1 is N - 1,
    newlines(N1, NLs, Tail).
