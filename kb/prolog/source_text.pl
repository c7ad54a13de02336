:- module(source_text,
          [ read_source/5,              % +File, :Check, +Options, -Values, -Diagnostics
            loc_line_col/3,             % +Loc, -Line, -Column
            subterm_line_col/4,         % +Loc, +SubPos, -Line, -Column
            arg_line_col/5,             % +Loc, +TermPos, +N, -Line, -Column
            subterm_text/3,             % +Loc, +SubPos, -Text
            sort_diagnostics/2          % +Diagnostics, -Sorted
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(option)).
:- use_module(library(pairs)).
:- use_module(library(apply)).
:- use_module(library(readutil)).
:- use_module(host, [message_text/2]).

/** <module> Reading text files that people write, term by term, with positions

Caretaker facts files and house test files are read the same careful way:
the file's size and, before any parsing, the length of its numbers and
names and the tokens per clause are checked (a scanner in C++,
`facts:'$scan_limits'/3`, registered by the embedding program, because
SWI-Prolog's reader cannot be stopped inside a huge integer); then each
term is read with its layout, a syntax error becomes a diagnostic at its
line and column and reading goes on after it. Nothing read is ever
called here: what to do with each term is the caller's Check.

A diagnostic is diagnostic(File, Line, Column, Severity, Code, Message);
lines and columns count from 1.
*/

:- meta_predicate read_source(+, 5, +, -, -).

%!  read_source(+File, :Check, +Options, -Values, -Diagnostics) is det.
%
%   Read File and call Check(Term, VarNames, TermPos, Loc, Result) on
%   each term, in file order: Loc locates the term (loc_line_col/3,
%   subterm_line_col/4) and Result must be ok(Value) (Value is added to
%   Values), ok(Value, Warnings) (a list of diagnostics as well), ok,
%   error(Diag) or warning(Diag). Diagnostics are the
%   file-level, syntax and Check problems, in file order. Options:
%
%     - limits(+Dict)
%       max_bytes, max_digits, max_name, max_tokens and max_diagnostics,
%       as facts:house_limits/1 (the default).
%     - noun(+Noun)
%       What a clause of this file is called in syntax hints
%       ("a fact ends with a full stop"); default `fact`.
%     - document(+Name)
%       What the file is called in file-level errors ("cannot read the
%       script: it does not exist"); default `file`.
%     - too_large(+Advice)
%       Said after "file is N bytes, over the limit": what to do.

read_source(File, Check, Options, Values, Diagnostics) :-
    must_be(atomic, File),
    (   option(limits(Limits), Options)
    ->  true
    ;   facts:house_limits(Limits)
    ),
    option(noun(Noun), Options, fact),
    option(too_large(Advice), Options, "split it into several files"),
    option(document(Doc), Options, file),
    (   \+ exists_file(File)
    ->  Values = [],
        format(string(NoFile), "cannot read the ~w: it does not exist", [Doc]),
        Diagnostics = [diagnostic(File, 0, 0, error, no_file, NoFile)]
    ;   size_file(File, Bytes),
        Bytes > Limits.max_bytes
    ->  Values = [],
        format(string(M), "~w is ~D bytes, over the limit of ~D; ~w",
               [Doc, Bytes, Limits.max_bytes, Advice]),
        Diagnostics = [diagnostic(File, 1, 1, error, file_too_large, M)]
    ;   catch(read_file_to_string(File, Text, [encoding(utf8)]), E, true),
        (   nonvar(E)
        ->  message_text(E, M),
            Values = [],
            Diagnostics = [diagnostic(File, 0, 0, error, unreadable, M)]
        ;   read_text(File, Text, Limits, r(Check, Noun), Values, Diagnostics)
        )
    ).

read_text(File, Text, Limits, How, Values, Diags) :-
    facts:'$scan_limits'(Text, limits(Limits.max_digits, Limits.max_name,
                                      Limits.max_tokens, 20), Problems),
    (   Problems \== []
    ->  Values = [],
        maplist(limit_diagnostic(File), Problems, Diags)
    ;   setup_call_cleanup(
            open_string(Text, In),
            read_terms(In, r(File, Text, Limits.max_diagnostics, How),
                       pos(0, 1, 0), Values, [], 0, Diags0),
            close(In)),
        reverse(Diags0, Diags)
    ).

limit_diagnostic(File, problem(Line, Col, Code, Message),
                 diagnostic(File, Line, Col, error, Code, Message)).

%   Pos0 = pos(Offset, Line, LineStart) is where the previous term began:
%   line numbers are found by scanning only the text between two terms,
%   so a file is scanned once, however many terms it holds.
read_terms(In, R, Pos0, Values, Acc, N, Diags) :-
    R = r(File, Text, MaxDiags, r(Check, Noun)),
    (   N >= MaxDiags
    ->  Values = [],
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
        ->  read_error_diagnostic(File, Text, Noun, Pos0, Pos1, Error, D),
            N1 is N + 1,
            (   \+ at_end_of_stream(In)
            ->  read_terms(In, R, Pos1, Values, [D|Acc], N1, Diags)
            ;   Values = [],
                Diags = [D|Acc]
            )
        ;   Term == end_of_file
        ->  Values = [],
            Diags = Acc
        ;   term_start(TermPos, Start),
            advance(Text, Start, Pos0, Pos1),
            call(Check, Term, Vars, TermPos, loc(File, Text, Pos1), Result),
            (   Result == ok
            ->  Values = Rest, Acc1 = Acc, N1 = N
            ;   Result = ok(Value)
            ->  Values = [Value|Rest], Acc1 = Acc, N1 = N
            ;   Result = ok(Value, Warnings)
            ->  Values = [Value|Rest], reverse(Warnings, RW), append(RW, Acc, Acc1), N1 = N
            ;   Result = warning(D)
            ->  Values = Rest, Acc1 = [D|Acc], N1 = N
            ;   Result = error(D)
            ->  Values = Rest, Acc1 = [D|Acc], N1 is N + 1
            ;   type_error(check_result, Result)
            ),
            read_terms(In, R, Pos1, Rest, Acc1, N1, Diags)
        )
    ).

%!  loc_line_col(+Loc, -Line, -Column) is det.
%
%   Where the term that Loc belongs to starts.

loc_line_col(loc(_, _, Pos), Line, Col) :-
    pos_line_col(Pos, Line, Col).

%!  subterm_line_col(+Loc, +SubPos, -Line, -Column) is det.
%
%   Where the subterm whose layout (from read_term/3's subterm_positions)
%   is SubPos starts, in the term that Loc belongs to; the term's own
%   start if SubPos has no position.

subterm_line_col(loc(_, Text, Pos0), SubPos, Line, Col) :-
    (   compound(SubPos),
        arg(1, SubPos, Start),
        integer(Start)
    ->  advance(Text, Start, Pos0, Pos)
    ;   Pos = Pos0
    ),
    pos_line_col(Pos, Line, Col).

%!  arg_line_col(+Loc, +TermPos, +N, -Line, -Column) is det.
%
%   Where argument N of the compound whose layout is TermPos starts;
%   where the term of Loc starts if the layout does not say.

arg_line_col(Loc, TermPos, N, Line, Col) :-
    (   nonvar(TermPos),
        TermPos = term_position(_, _, _, _, ArgsPos),
        nth1(N, ArgsPos, APos)
    ->  subterm_line_col(Loc, APos, Line, Col)
    ;   loc_line_col(Loc, Line, Col)
    ).

%!  subterm_text(+Loc, +SubPos, -Text) is det.
%
%   Text is the source of the subterm whose layout is SubPos, as written
%   (comments included), with each run of layout characters made one
%   space, so that it fits on one line of a report. "" if SubPos has no
%   position.

subterm_text(loc(_, Source, _), SubPos, Text) :-
    (   compound(SubPos),
        arg(1, SubPos, From), integer(From),
        arg(2, SubPos, To), integer(To),
        To >= From
    ->  Len is To - From,
        sub_string(Source, From, Len, _, Raw),
        split_string(Raw, " \t\n\r", " \t\n\r", Words0),
        exclude(==(""), Words0, Words),
        atomic_list_concat(Words, ' ', Atom),
        atom_string(Atom, Text)
    ;   Text = ""
    ).

%!  sort_diagnostics(+Diagnostics, -Sorted) is det.
%
%   Sorted by file, line and column, stable for equal places.

sort_diagnostics(Diags, Sorted) :-
    map_list_to_pairs(diag_key, Diags, Keyed),
    keysort(Keyed, SortedPairs),
    pairs_values(SortedPairs, Sorted).

diag_key(diagnostic(F, L, C, _, _, _), k(F, L, C)).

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

term_start(Pos, Start) :-
    nonvar(Pos),
    arg(1, Pos, Start),
    integer(Start),
    !.
term_start(_, 0).

% SWI-Prolog gives no position for an unclosed block comment: point at
% the first /* after the previous term.
read_error_diagnostic(File, Text, _, Pos0, Pos,
                      error(syntax_error(end_of_file_in_block_comment), _),
                      diagnostic(File, Line, Col, error, syntax,
                                 "syntax error: a /* comment is not closed with */")) :-
    Pos0 = pos(O0, _, _),
    sub_string(Text, B, _, _, "/*"), B >= O0,
    !,
    advance(Text, B, Pos0, Pos),
    pos_line_col(Pos, Line, Col).
read_error_diagnostic(File, Text, Noun, Pos0, Pos,
                      error(syntax_error(What), stream(_, _, _, CharNo)),
                      diagnostic(File, Line, Col, error, syntax, Message)) :-
    integer(CharNo),
    !,
    advance(Text, CharNo, Pos0, Pos),   % columns from the character offset,
    pos_line_col(Pos, Line, Col),       % as for terms (SWI's LinePos is off by one)
    syntax_message(What, Noun, Message).
read_error_diagnostic(File, _, _, Pos, Pos, Error, diagnostic(File, 0, 0, error, syntax, M)) :-
    message_text(Error, M).

syntax_message(What, Noun, Message) :-
    (   syntax_hint(What, Noun, Hint)
    ->  true
    ;   format(string(Hint), "check the brackets, quotes and commas of this ~w", [Noun])
    ),
    (   atom(What) -> atomic_list_concat(Words, '_', What),
                      atomic_list_concat(Words, ' ', Text)
    ;   term_string(What, Text)
    ),
    format(string(Message), "syntax error: ~w; ~w", [Text, Hint]).

syntax_hint(operator_expected, Noun, Hint) :-
    format(string(Hint), "a ~w ends with a full stop and its arguments are separated by commas", [Noun]).
syntax_hint(end_of_clause_expected, Noun, Hint) :-
    format(string(Hint), "end each ~w with a full stop", [Noun]).
syntax_hint(cannot_start_term, _, "check for a missing argument or an extra comma").
syntax_hint(end_of_file, Noun, Hint) :-
    format(string(Hint), "the last ~w has no full stop", [Noun]).
syntax_hint(end_of_file_in_quoted(_), _, "a quote is not closed").
syntax_hint(illegal_number, _, "write numbers as digits, e.g. 100 or 2.5").
