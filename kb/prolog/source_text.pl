:- module(source_text,
          [ read_source/5,              % +File, :Check, +Options, -Values, -Diagnostics
            loc_line_col/3,             % +Loc, -Line, -Column
            subterm_line_col/4,         % +Loc, +SubPos, -Line, -Column
            subterm_loc/3,              % +Loc, +SubPos, -SubLoc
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
SWI-Prolog's reader cannot be stopped inside a huge integer), and so
is, on the bytes, that the file is well-formed UTF-8
(`facts:'$utf8_problem'/2`: 9.0.4's reader reads freed memory on a
damaged sequence, docs/fuzzing.md findings 14 and 16); then each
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
%   error(Diag), warning(Diag) or all(Results), a list of these (for a
%   term that holds several, such as facts joined by a comma).
%   Diagnostics are the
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
%     - unit_hint(+Module:Name)
%       Called as Name(Functor, ArgN, Hint) when a unit follows a number
%       in argument ArgN of Functor(...) (`300cm`): Hint says how such
%       numbers are written ("costs are plain numbers"). Without it, or
%       if it fails, a general hint.
%
%   Syntax errors name the common mistakes: a unit after a number, a
%   `#` comment, a name with spaces, a missing full stop. A missing full
%   stop is one error: the clause before it and the one after are still
%   read (the reader alone would swallow the next clause).

read_source(File, Check, Options, Values, Diagnostics) :-
    must_be(atomic, File),
    (   option(limits(Limits), Options)
    ->  true
    ;   facts:house_limits(Limits)
    ),
    option(noun(Noun), Options, fact),
    option(too_large(Advice), Options, "split it into several files"),
    option(document(Doc), Options, file),
    option(unit_hint(Units), Options, _),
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
    ;   facts:'$utf8_problem'(File, Problem),
        Problem \== none
    ->  Values = [],
        limit_diagnostic(File, Problem, D),
        Diagnostics = [D]
    ;   catch(read_file_to_string(File, Text, [encoding(utf8)]), E, true),
        (   nonvar(E)
        ->  message_text(E, M),
            Values = [],
            Diagnostics = [diagnostic(File, 0, 0, error, unreadable, M)]
        ;   read_text(File, Text, Limits, r(Check, Noun, Units), Values, Diagnostics)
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
            read_terms(In, 0, r(File, Text, Limits.max_diagnostics, How),
                       pos(0, 1, 0), Values, [], 0, Diags0),
            close(In)),
        reverse(Diags0, Diags)
    ).

limit_diagnostic(File, problem(Line, Col, Code, Message),
                 diagnostic(File, Line, Col, error, Code, Message)).

%   Pos0 = pos(Offset, Line, LineStart) is where the previous term began:
%   line numbers are found by scanning only the text between two terms,
%   so a file is scanned once, however many terms it holds. In is a
%   stream on the text from offset Delta on (read_term/3 counts its
%   positions from Delta). After a mistake that the reader's own recovery
%   (skipping to the next full stop) would make worse, such as a missing
%   full stop, which would swallow the next clause, reading resumes on a
%   new stream where the mistake ends.
read_terms(In, Delta, R, Pos0, Values, Acc, N, Diags) :-
    R = r(File, _, MaxDiags, _),
    (   N >= MaxDiags
    ->  Values = [],
        Diags = [diagnostic(File, 0, 0, error, too_many_errors,
                            "too many errors; fix these and check again")|Acc]
    ;   character_count(In, C0),
        catch(read_term(In, Term,
                        [ subterm_positions(TermPos0),
                          variable_names(Vars),
                          syntax_errors(error),
                          module(facts_syntax),
                          backquoted_string(false)
                        ]),
              Error, true),
        (   nonvar(Error)
        ->  Start is Delta + C0,
            character_count(In, C1),        % after the next full stop
            End is Delta + C1,
            N1 is N + 1,
            read_error(R, Start-End, Delta, Pos0, Error, D, Pos1, Recovery),
            (   Recovery = resume(Resume, Recovered)
            ->  check_terms(Recovered, R, Pos1, Pos2, Values, Rest, [D|Acc], Acc1, N1, N2),
                resume_at(Resume, R, Pos2, Rest, Acc1, N2, Diags)
            ;   \+ at_end_of_stream(In)
            ->  read_terms(In, Delta, R, Pos1, Values, [D|Acc], N1, Diags)
            ;   Values = [],
                Diags = [D|Acc]
            )
        ;   Term == end_of_file
        ->  Values = [],
            Diags = Acc
        ;   shift_positions(TermPos0, Delta, TermPos),
            check_terms([t(Term, Vars, TermPos)], R, Pos0, Pos1, Values, Rest, Acc, Acc1, N, N1),
            read_terms(In, Delta, R, Pos1, Rest, Acc1, N1, Diags)
        )
    ).

%   Read on from offset Resume of the text, on a stream of its own.
resume_at(Resume, R, Pos0, Values, Acc, N, Diags) :-
    R = r(_, Text, _, _),
    string_length(Text, Len),
    (   Resume >= Len
    ->  Values = [],
        Diags = Acc
    ;   RestLen is Len - Resume,
        sub_string(Text, Resume, RestLen, 0, Rest),
        setup_call_cleanup(
            open_string(Rest, In),
            read_terms(In, Resume, R, Pos0, Values, Acc, N, Diags),
            close(In))
    ).

%   check_terms(+Terms, +R, +Pos0, -Pos, -Values, ?Tail, +Acc0, -Acc, +N0, -N)
%   Call the caller's Check on each t(Term, Vars, TermPos), positions
%   already in offsets of the whole text.
check_terms([], _, Pos, Pos, Values, Values, Acc, Acc, N, N).
check_terms([t(Term, Vars, TermPos)|Ts], R, Pos0, Pos, Values, Tail, Acc0, Acc, N0, N) :-
    R = r(File, Text, _, r(Check, _, _)),
    term_start(TermPos, Start),
    advance(Text, Start, Pos0, Pos1),
    Loc = loc(File, Text, Pos1),
    (   empty_compound(Term, TermPos, Empty, EPos)
    ->  compound_name_arity(Empty, Name, 0),
        subterm_line_col(Loc, EPos, ELine, ECol),
        format(string(M), "~q() has empty brackets: write ~q without them, or give its arguments", [Name, Name]),
        Result = error(diagnostic(File, ELine, ECol, error, empty_arguments, M))
    ;   call(Check, Term, Vars, TermPos, Loc, Result)
    ),
    add_result(Result, Values, Values1, Acc0, Acc1, N0, N1),
    check_terms(Ts, R, Pos1, Pos, Values1, Tail, Acc1, Acc, N1, N).

% SWI-Prolog 7 reads name() as a compound of no arguments, which most
% builtins refuse (functor/3: "compound_non_zero_arity expected"): inside
% any reader's checks that became an internal error instead of a
% diagnostic (fuzz finding 18). The first such subterm, with its layout
% when read_term/3 gave one.
empty_compound(Term, Pos, Empty, EPos) :-
    compound(Term),
    (   compound_name_arity(Term, _, 0)
    ->  Empty = Term, EPos = Pos
    ;   compound_name_arity(Term, _, Arity),
        between(1, Arity, N),
        arg(N, Term, Arg),
        arg_layout(Pos, Term, N, ArgPos),
        empty_compound(Arg, ArgPos, Empty, EPos)
    ->  true
    ).

% The layout of argument N, where read_term/3's positions give it (a
% compound's arguments; a list's elements and tail); otherwise none.
arg_layout(Pos, _, N, ArgPos) :-
    nonvar(Pos),
    Pos = term_position(_, _, _, _, ArgsPos),
    nth1(N, ArgsPos, ArgPos0),
    !,
    ArgPos = ArgPos0.
arg_layout(Pos, _, N, ArgPos) :-
    nonvar(Pos),
    Pos = parentheses_term_position(_, _, Inner),
    !,
    arg_layout(Inner, _, N, ArgPos).
arg_layout(Pos, [_|_], N, ArgPos) :-
    nonvar(Pos),
    Pos = list_position(_, _, [H|Es], Tail),
    !,
    (   N =:= 1
    ->  ArgPos = H
    ;   Es = [E|More]
    ->  term_start(E, From),
        ArgPos = list_position(From, _, [E|More], Tail)
    ;   Tail == none
    ->  ArgPos = none
    ;   ArgPos = Tail
    ).
arg_layout(_, _, _, none).

add_result(Result, Values, Rest, Acc0, Acc, N0, N) :-
    (   Result == ok
    ->  Values = Rest, Acc = Acc0, N = N0
    ;   Result = ok(Value)
    ->  Values = [Value|Rest], Acc = Acc0, N = N0
    ;   Result = ok(Value, Warnings)
    ->  Values = [Value|Rest], reverse(Warnings, RW), append(RW, Acc0, Acc), N = N0
    ;   Result = warning(D)
    ->  Values = Rest, Acc = [D|Acc0], N = N0
    ;   Result = error(D)
    ->  Values = Rest, Acc = [D|Acc0], N is N0 + 1
    ;   Result = all(Results)
    ->  foldl(add_one_result, Results, Values-(Acc0-N0), Rest-(Acc-N))
    ;   type_error(check_result, Result)
    ).

add_one_result(Result, Values-(Acc0-N0), Rest-(Acc-N)) :-
    add_result(Result, Values, Rest, Acc0, Acc, N0, N).

%   shift_positions(+Pos0, +Delta, -Pos): every offset in a layout term
%   of read_term/3 moved by Delta (its integers are all offsets).
shift_positions(Pos, 0, Pos) :- !.
shift_positions(Pos0, Delta, Pos) :-
    shift_(Pos0, Delta, Pos).

shift_(X, D, Y) :- integer(X), !, Y is X + D.
shift_(X, D, Y) :-
    compound(X), !,
    compound_name_arguments(X, Name, Args0),
    shift_args(Args0, D, Args),
    compound_name_arguments(Y, Name, Args).
shift_(X, _, X).

shift_args([], _, []).
shift_args([A0|As0], D, [A|As]) :- shift_(A0, D, A), shift_args(As0, D, As).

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

subterm_line_col(Loc, SubPos, Line, Col) :-
    subterm_loc(Loc, SubPos, loc(_, _, Pos)),
    pos_line_col(Pos, Line, Col).

%!  subterm_loc(+Loc, +SubPos, -SubLoc) is det.
%
%   SubLoc locates the subterm whose layout is SubPos as Loc locates its
%   term: for checking a part of a term (each fact of `a, b`) as a term
%   of its own. Loc itself if SubPos has no position.

subterm_loc(loc(File, Text, Pos0), SubPos, loc(File, Text, Pos)) :-
    (   compound(SubPos),
        arg(1, SubPos, Start),
        integer(Start)
    ->  advance(Text, Start, Pos0, Pos)
    ;   Pos = Pos0
    ).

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

%   read_error(+R, +Start-End, +Delta, +Pos0, +Error, -Diag, -Pos, -Recovery)
%   The diagnostic of a syntax error in the clause from offset Start
%   (its layout and comments before it included) to End (where the
%   reader stopped). Pos is where
%   later terms are counted from. Recovery is `none` (read on where the
%   reader stopped, after the next full stop) or resume(Offset, Terms):
%   Terms, the clauses recovered from the text before the mistake, are
%   checked, and reading resumes at Offset.

% SWI-Prolog gives no position for an unclosed block comment: point at
% the first /* after the previous term.
read_error(r(File, Text, _, _), _, _, Pos0,
           error(syntax_error(end_of_file_in_block_comment), _),
           diagnostic(File, Line, Col, error, syntax,
                      "syntax error: a /* comment is not closed with */"), Pos, none) :-
    Pos0 = pos(O0, _, _),
    sub_string(Text, B, _, _, "/*"), B >= O0,
    !,
    advance(Text, B, Pos0, Pos),
    pos_line_col(Pos, Line, Col).
read_error(r(File, Text, _, r(_, Noun, Units)), Span, Delta, Pos0,
           error(syntax_error(What), stream(_, _, _, CharNo0)),
           diagnostic(File, Line, Col, error, syntax, Message), Pos, Recovery) :-
    integer(CharNo0),
    !,
    CharNo is Delta + CharNo0,
    (   mistake(Text, Span, CharNo, What, Noun, Units, At, Message0, Recovery0)
    ->  Message = Message0, Recovery = Recovery0
    ;   At = CharNo, Recovery = none,
        syntax_message(What, Noun, Message)
    ),
    advance(Text, At, Pos0, DiagPos),   % columns from the character offset,
    pos_line_col(DiagPos, Line, Col),   % as for terms (SWI's LinePos is off by one)
    (   Recovery == none
    ->  Pos = DiagPos
    ;   Pos = Pos0                      % recovered clauses start before At
    ).
read_error(r(File, _, _, _), _, _, Pos, Error, diagnostic(File, 0, 0, error, syntax, M), Pos, none) :-
    message_text(Error, M).

%   mistake(+Text, +Start-End, +CharNo, +What, +Noun, +Units, -At, -Message, -Recovery)
%   A common mistake that explains the syntax error SWI-Prolog reported
%   at CharNo (the character before the token it could not use) in the
%   clause from offset Start to End: a # comment, a unit after a number,
%   a name with spaces, a missing full stop. At is the offset to report.
mistake(Text, Start-End, CharNo, What, Noun, Units, At, Message, Recovery) :-
    string_length(Text, Len),
    ClauseLen is max(End, CharNo + 1) - Start,
    ClauseLen =< 100000,                % hints for clauses people write
    ClauseLen1 is min(ClauseLen, Len - Start),
    sub_string(Text, Start, ClauseLen1, _, Clause),
    string_codes(Clause, Codes),
    tokens(Codes, Start, Tokens),
    Tokens = [First|_],
    (   First = tok(symbol, HashAt, _),
        sub_string(Text, HashAt, 1, _, "#")
    ->  At = HashAt,
        Message = "syntax error: comments start with %, not #",
        line_end(Text, HashAt, Resume),
        Recovery = resume(Resume, [])
    ;   What == end_of_file
    ->  clause_end(Tokens, Last),
        Last = tok(_, _, At),
        complete_clause(Text, Start, At, Terms),
        format(string(Message), "syntax error: missing full stop: the last ~w has no full stop", [Noun]),
        Recovery = resume(Len, Terms)
    ;   error_token(Tokens, CharNo, Before, Err),
        Before = [Prev|_],
        depth(Before, Depth),
        mistake_at(Depth, Prev, Err, Before, Tokens, Text, Start, Noun, Units, At, Message, Recovery)
    ).

% A unit after a number: 300cm, 0.9 m.
mistake_at(Depth, tok(number, NFrom, NTo), tok(word, UFrom, UTo), Before, _, Text, _, _, Units,
           UFrom, Message, none) :-
    Depth >= 1,
    !,
    clause_arg(Before, Text, Name, ArgN),
    NLen is NTo - NFrom, sub_string(Text, NFrom, NLen, _, Number),
    WLen is UTo - NFrom, sub_string(Text, NFrom, WLen, _, Written),
    format(string(Fix), "write ~w, not ~w", [Number, Written]),
    (   nonvar(Units), call(Units, Name, ArgN, Hint)
    ->  format(string(Message), "syntax error: no units: ~w; ~w", [Hint, Fix])
    ;   format(string(Message), "syntax error: no units: ~w", [Fix])
    ).
% A name with spaces: living room.
mistake_at(Depth, Prev, Err, _, Tokens, Text, _, _, _, From, Message, none) :-
    Depth >= 1,
    Prev = tok(word, From, _),
    Err = tok(ErrKind, _, _),
    memberchk(ErrKind, [word, number]),
    name_run(Tokens, Text, Prev, To),
    !,
    Len is To - From,
    sub_string(Text, From, Len, _, Name),
    format(string(Message), "syntax error: quote names with spaces: '~w'", [Name]).
% A missing full stop: the clause before is complete, the next starts on
% a later line (or is name( on the same line).
mistake_at(0, tok(Kind, _, PrevEnd), Err, _, Tokens, Text, Start, Noun, _, PrevEnd, Message,
           resume(PrevEnd, Terms)) :-
    memberchk(Kind, [close(0')), word, number, quoted, close(0'])]),
    Err = tok(_, ErrFrom, _),
    (   GapLen is ErrFrom - PrevEnd,
        sub_string(Text, PrevEnd, GapLen, _, Gap),
        sub_string(Gap, _, _, _, "\n")
    ->  true
    ;   Kind = close(0')),
        Err = tok(word, _, ErrTo),
        append(_, [Err, tok(open(0'(), ErrTo, _)|_], Tokens)
    ),
    !,
    complete_clause(Text, Start, PrevEnd, Terms),
    format(string(Message), "syntax error: missing full stop: end each ~w with a full stop", [Noun]).

%   complete_clause(+Text, +Start, +End, -Terms): the text from Start to
%   End with a full stop added, if that reads as one clause.
complete_clause(Text, Start, End, Terms) :-
    Len is End - Start,
    sub_string(Text, Start, Len, _, Part),
    string_concat(Part, " .", Clause),
    (   catch(setup_call_cleanup(
                  open_string(Clause, In),
                  ( read_term(In, Term, [ subterm_positions(Pos0),
                                          variable_names(Vars),
                                          syntax_errors(error),
                                          module(facts_syntax),
                                          backquoted_string(false) ]),
                    read_term(In, EOF, [syntax_errors(quiet)]) ),
                  close(In)),
              _, fail),
        Term \== end_of_file,
        EOF == end_of_file
    ->  shift_positions(Pos0, Start, Pos),
        Terms = [t(Term, Vars, Pos)]
    ;   Terms = []
    ).

% The offset just after the end of the line that Offset is on.
line_end(Text, Offset, End) :-
    (   sub_string(Text, B, _, _, "\n"), B >= Offset
    ->  End is B + 1
    ;   string_length(Text, End)
    ).

%   error_token(+Tokens, +CharNo, -Before, -Err): Err is the first token
%   after CharNo, Before the tokens before it, nearest first.
error_token(Tokens, CharNo, Before, Err) :-
    error_token_(Tokens, CharNo, [], Before, Err).

error_token_([T|Ts], CharNo, Acc, Before, Err) :-
    T = tok(_, From, _),
    (   From > CharNo
    ->  Before = Acc, Err = T
    ;   error_token_(Ts, CharNo, [T|Acc], Before, Err)
    ).

% The last token of a clause without its full stop.
clause_end(Tokens, Last) :-
    last(Tokens, Last),
    Last \= tok(end, _, _).

% Bracket depth after Before (nearest first).
depth(Before, Depth) :-
    foldl(depth_step, Before, 0, Depth).

depth_step(tok(open(_), _, _), D0, D) :- !, D is D0 + 1.
depth_step(tok(close(_), _, _), D0, D) :- !, D is D0 - 1.
depth_step(_, D, D).

%   clause_arg(+Before, +Text, -Name, -ArgN): the unclosed compound
%   around the end of Before (nearest first) and which argument is there.
clause_arg(Before, Text, Name, ArgN) :-
    clause_arg_(Before, 0, 1, Text, Name, ArgN).

clause_arg_([T|Ts], Depth, ArgN0, Text, Name, ArgN) :-
    (   T = tok(open(0'(), _, _), Depth =:= 0
    ->  Ts = [tok(word, F, To)|_],
        L is To - F,
        sub_atom_of(Text, F, L, Name),
        ArgN = ArgN0
    ;   T = tok(open(_), _, _)
    ->  D1 is Depth - 1,
        (   D1 < 0 -> fail ; clause_arg_(Ts, D1, ArgN0, Text, Name, ArgN) )
    ;   T = tok(close(_), _, _)
    ->  D1 is Depth + 1,
        clause_arg_(Ts, D1, ArgN0, Text, Name, ArgN)
    ;   T = tok(punct(0',), _, _), Depth =:= 0
    ->  A1 is ArgN0 + 1,
        clause_arg_(Ts, Depth, A1, Text, Name, ArgN)
    ;   clause_arg_(Ts, Depth, ArgN0, Text, Name, ArgN)
    ).

sub_atom_of(Text, From, Len, Atom) :-
    sub_string(Text, From, Len, _, S),
    atom_string(Atom, S).

%   name_run(+Tokens, +Text, +First, -To): First and the words and
%   numbers after it, separated only by spaces on one line, end at To;
%   at least two of them.
name_run(Tokens, Text, First, To) :-
    append(_, [First|After], Tokens),
    !,
    First = tok(_, _, End0),
    run_words(After, Text, End0, To),
    To > End0.

run_words([tok(Kind, From, To0)|Ts], Text, End0, To) :-
    memberchk(Kind, [word, number]),
    From > End0,
    Len is From - End0,
    sub_string(Text, End0, Len, _, Gap),
    string_codes(Gap, Cs),
    forall(member(C, Cs), memberchk(C, [0'\s, 0'\t])),
    !,
    run_words(Ts, Text, To0, To).
run_words(_, _, To, To).

%   tokens(+Codes, +Offset, -Tokens): a light tokenizer, enough to name
%   the mistakes above: tok(Kind, From, To), Kind one of word (an atom
%   starting lower case), var, number, quoted, symbol (#, :-, ...),
%   open(C), close(C), punct(C) (a comma or |), end (a full stop) or
%   other. Layout and comments are skipped.
tokens([], _, []).
tokens([C|Cs], O, Ts) :-
    code_class(C, Class),
    tokens_(Class, C, Cs, O, Ts).

tokens_(space, _, Cs, O, Ts) :-
    !,
    O1 is O + 1,
    tokens(Cs, O1, Ts).
tokens_(percent, _, Cs, O, Ts) :-
    !,
    O0 is O + 1,
    skip_line(Cs, O0, Rest, O1),
    tokens(Rest, O1, Ts).
tokens_(slash, _, [0'*|Cs1], O, Ts) :-
    !,
    O2 is O + 2,
    skip_block(Cs1, O2, Rest, O1),
    tokens(Rest, O1, Ts).
tokens_(Class, C, Cs, O, [tok(Kind, O, O1)|Ts]) :-
    O0 is O + 1,
    token(Class, C, Cs, O0, Kind, Rest, O1),
    tokens(Rest, O1, Ts).

skip_line([], O, [], O).
skip_line([C|Cs], O, Rest, O1) :-
    O2 is O + 1,
    (   C == 0'\n -> Rest = Cs, O1 = O2 ; skip_line(Cs, O2, Rest, O1) ).

skip_block([], O, [], O).
skip_block([0'*, 0'/|Cs], O, Cs, O1) :- !, O1 is O + 2.
skip_block([_|Cs], O, Rest, O1) :- O2 is O + 1, skip_block(Cs, O2, Rest, O1).

%   token(+Class, +C, +Cs, +O0, -Kind, -Rest, -O1): the token that starts
%   with C (of code_class Class), its Kind, and the codes after it.
token(word, _, Cs, O0, word, Rest, O1) :- !, span(csym, Cs, O0, Rest, O1).
token(var, _, Cs, O0, var, Rest, O1) :- !, span(csym, Cs, O0, Rest, O1).
token(digit, _, Cs, O0, number, Rest, O1) :- !, number_rest(Cs, O0, Rest, O1).
token(quote, C, Cs, O0, quoted, Rest, O1) :- !, quoted(Cs, C, O0, Rest, O1).
token(open, C, Cs, O0, open(C), Cs, O0) :- !.
token(close, C, Cs, O0, close(C), Cs, O0) :- !.
token(punct, C, Cs, O0, punct(C), Cs, O0) :- !.
token(dot, _, Cs, O0, end, Cs, O0) :-
    ( Cs == [] ; Cs = [N|_], ( code_type(N, space) ; N == 0'% ) ),
    !.
token(Class, _, Cs, O0, symbol, Rest, O1) :-
    symbol_class(Class),
    !,
    span_symbol(Cs, O0, Rest, O1).
token(_, _, Cs, O0, other, Cs, O0).

symbol_class(symbol).
symbol_class(dot).
symbol_class(slash).

%   code_class(+C, -Class): how the tokenizer takes the code C: space,
%   percent, slash, word (lower case), var (upper case or _), digit,
%   quote, open, close, punct, dot, symbol or other. The classes of ASCII
%   are a table made when this module is compiled (ascii_class/2, one
%   indexed lookup instead of the tests of char_class/2 for every code of
%   every clause with a syntax error: the facts fuzz target's largest
%   cost, docs/fuzzing.md).
code_class(C, Class) :-
    (   C < 128
    ->  ascii_class(C, Class)
    ;   letter_class(C, Class)
    ).

% No quote, bracket, punctuation or symbol character is beyond ASCII.
letter_class(C, Class) :-
    (   code_type(C, space) -> Class = space
    ;   code_type(C, lower) -> Class = word
    ;   code_type(C, csymf) -> Class = var
    ;   code_type(C, digit) -> Class = digit
    ;   Class = other
    ).

symbol_char(C) :- memberchk(C, `#$&*+-./:<=>?@^~\\`).

char_class(C, Class) :-
    (   code_type(C, space) -> Class = space
    ;   C == 0'% -> Class = percent
    ;   C == 0'/ -> Class = slash
    ;   code_type(C, lower) -> Class = word
    ;   code_type(C, csymf) -> Class = var
    ;   code_type(C, digit) -> Class = digit
    ;   memberchk(C, [0'\', 0'", 0'`]) -> Class = quote
    ;   memberchk(C, [0'(, 0'[, 0'{]) -> Class = open
    ;   memberchk(C, [0'), 0'], 0'}]) -> Class = close
    ;   memberchk(C, [0',, 0'|]) -> Class = punct
    ;   C == 0'. -> Class = dot
    ;   symbol_char(C) -> Class = symbol
    ;   Class = other
    ).

term_expansion(ascii_class_table, Clauses) :-
    findall(ascii_class(C, Class), ( between(0, 127, C), char_class(C, Class) ), Clauses).
ascii_class_table.

span(Type, [C|Cs], O, Rest, O1) :-
    code_type(C, Type), !,
    O2 is O + 1,
    span(Type, Cs, O2, Rest, O1).
span(_, Cs, O, Cs, O).

number_rest(Cs0, O0, Rest, O1) :-
    span(digit, Cs0, O0, Cs1, O2),
    (   Cs1 = [0'., D|Cs2], code_type(D, digit)
    ->  O3 is O2 + 2, span(digit, Cs2, O3, Rest, O1)
    ;   Rest = Cs1, O1 = O2
    ).

quoted([], _, O, [], O).
quoted([C|Cs], Q, O, Rest, O1) :-
    O2 is O + 1,
    (   C == 0'\\, Cs = [_|Cs1]
    ->  O3 is O2 + 1, quoted(Cs1, Q, O3, Rest, O1)
    ;   C == Q, Cs = [Q|Cs1]
    ->  O3 is O2 + 1, quoted(Cs1, Q, O3, Rest, O1)
    ;   C == Q
    ->  Rest = Cs, O1 = O2
    ;   quoted(Cs, Q, O2, Rest, O1)
    ).


span_symbol([C|Cs], O, Rest, O1) :-
    code_class(C, Class),
    symbol_class(Class),
    !,
    O2 is O + 1,
    span_symbol(Cs, O2, Rest, O1).
span_symbol(Cs, O, Cs, O).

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
