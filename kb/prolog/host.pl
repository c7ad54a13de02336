:- module(host,
          [ parse_goal/3,               % +Text, -Goal, -Bindings
            message_text/2,             % +Term, -String
            load_rules/1                % +File
          ]).
:- use_module(library(error)).

/** <module> Glue between the C++ engine and Prolog

Parsing of goal text from C++ callers, with the same lexical caps as
facts files (a million-digit integer in a query must not hang the
reader), rendering of exceptions as the text SWI-Prolog would print,
and the loader of the rule modules. The engine loads this file first and
loads the rules through load_rules/1; everything else C++ calls is in
module api (api.pl). Limits for untrusted goals are in limited_call.pl.

```
?- parse_goal("route(kitchen, To, R)", G, B).
G = route(kitchen, _A, _B), B = ['To'=_A, 'R'=_B].
```
*/

%!  parse_goal(+Text, -Goal, -Bindings) is det.
%
%   Goal is the term in Text; Bindings is its variable_names list.
%
%   @error syntax_error(What) if Text is not a term.
%   @error resource_error(query_size) if Text breaks the caps.

parse_goal(Text, Goal, Bindings) :-
    must_be(text, Text),
    check_caps(Text),
    term_string(Goal, Text, [variable_names(Bindings), syntax_errors(error)]),
    (   Goal == end_of_file
    ->  syntax_error(empty_goal)
    ;   must_be(callable, Goal)
    ).

check_caps(Text) :-
    string_length(Text, Len),
    (   Len > 65536
    ->  resource_error(query_size)
    ;   facts:'$scan_limits'(Text, limits(1000, 4096, 100000, 1), Problems),
        (   Problems = [problem(_, _, Quoted, _)|_],
            memberchk(Quoted, [char_code, radix_number])
        ->  syntax_error(Quoted)        % (the C++ host refuses it first)
        ;   Problems = [problem(_, _, Code, Message)|_]
        ->  throw(error(resource_error(query_size), context(Code, Message)))
        ;   true
        )
    ).

%!  message_text(+Term, -String) is det.
%
%   String is the message SWI-Prolog prints for the exception Term,
%   without the "ERROR: " prefix.

message_text(Term, String) :-
    catch(( '$messages':translate_message(Term, Lines, []),
            with_output_to(string(String0),
                           print_message_lines(current_output, '', Lines)),
            split_string(String0, "", "\n", [String])
          ),
          _,
          format(string(String), "~q", [Term])).

%!  load_rules(+File) is det.
%
%   Load the Prolog source File. Unlike consult/1, a file that loads with
%   errors or warnings is an exception, so that a broken rule module
%   stops the program at start-up instead of leaving a predicate
%   undefined until some query needs it.
%
%   @error rules_not_loaded(File, Messages) listing each message.

:- thread_local loading/0, load_problem/1.
:- multifile user:message_hook/3.
:- dynamic user:message_hook/3.

user:message_hook(Term, Kind, _) :-
    loading,
    memberchk(Kind, [error, warning]),
    message_text(Term, Text),
    assertz(load_problem(Text)),
    fail.

load_rules(File) :-
    retractall(load_problem(_)),
    setup_call_cleanup(
        asserta(loading),
        load_files(user:File, []),
        retractall(loading)),
    findall(T, retract(load_problem(T)), Problems),
    (   Problems == []
    ->  true
    ;   throw(error(rules_not_loaded(File, Problems), _))
    ).

:- multifile prolog:error_message//1.
prolog:error_message(rules_not_loaded(File, Problems)) -->
    [ 'rule file ~w did not load cleanly:'-[File] ],
    problem_lines(Problems).

problem_lines([]) --> [].
problem_lines([P|Ps]) --> [nl, '  ~w'-[P]], problem_lines(Ps).
