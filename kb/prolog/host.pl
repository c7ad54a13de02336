:- module(hestia_host,
          [ parse_goal/3,               % +Text, -Goal, -Bindings
            parse_clause/3,             % +Text, -Clause, -Bindings
            message_text/2,             % +Term, -String
            load_rules/1,               % +File
            limited_call/2              % :Goal, +Limits
          ]).
:- use_module(library(error)).
:- use_module(library(sandbox)).
:- use_module(library(time)).

/** <module> Glue between the C++ engine and Prolog

Parsing of goal text from C++ callers, with the same lexical caps as
facts files (a million-digit integer in a query must not hang the
reader), and rendering of exceptions as the text SWI-Prolog would print.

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

%!  parse_clause(+Text, -Clause, -Bindings) is det.
%
%   As parse_goal/3, for a clause to assert.

parse_clause(Text, Clause, Bindings) :-
    parse_goal(Text, Clause, Bindings).

check_caps(Text) :-
    string_length(Text, Len),
    (   Len > 65536
    ->  resource_error(query_size)
    ;   facts:'$scan_limits'(Text, limits(1000, 4096, 100000, 1), Problems),
        (   Problems = [problem(_, _, Code, Message)|_]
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

%!  limited_call(:Goal, +Limits) is nondet.
%
%   Call Goal under Limits, a term limits(Seconds, Inferences, Sandbox):
%   Seconds of wall time for the whole run of Goal including
%   backtracking into it (0: none), at most Inferences (0: none), and if
%   Sandbox is `true`, only when library(sandbox) finds Goal free of side
%   effects (no files, shell, assert, halt, ...).
%
%   @error time_limit_exceeded when the time runs out.
%   @error resource_error(inferences) when the inferences run out.
%   @error permission_error(call, sandboxed, G) for an unsafe Goal.

:- meta_predicate limited_call(0, +).

limited_call(Goal, limits(Seconds, Inferences, Sandbox)) :-
    must_be(nonneg, Inferences),
    must_be(number, Seconds),
    (   Sandbox == true
    ->  read_only_goal(Goal),
        safe_goal(Goal)
    ;   true
    ),
    (   Seconds > 0
    ->  setup_call_cleanup(
            alarm(Seconds, throw(time_limit_exceeded), Id, [install(true)]),
            inference_limited(Goal, Inferences),
            remove_alarm(Id))
    ;   inference_limited(Goal, Inferences)
    ).

% library(sandbox) accepts assert and retract of dynamic predicates that
% are visible in the goal's module, and the house facts are (measured:
% retract(room(kitchen)) passed safe_goal/1). So a sandboxed goal may not
% mention any database change at all, wherever it sits in the goal.
read_only_goal(Goal) :-
    (   sub_term(T, Goal),
        callable(T),
        functor(T, Name, Arity),
        database_change(Name, Arity)
    ->  permission_error(modify, database, T)
    ;   true
    ).

database_change(assert, 1).
database_change(asserta, 1).
database_change(assertz, 1).
database_change(assert, 2).
database_change(asserta, 2).
database_change(assertz, 2).
database_change(retract, 1).
database_change(retractall, 1).
database_change(abolish, 1).
database_change(abolish, 2).
database_change(erase, 1).
database_change(recorda, 2).
database_change(recorda, 3).
database_change(recordz, 2).
database_change(recordz, 3).
database_change(flag, 3).
database_change(nb_setval, 2).
database_change(b_setval, 2).
database_change(transaction, 1).
database_change(set_prolog_flag, 2).

inference_limited(Goal, 0) :-
    !,
    call(Goal).
inference_limited(Goal, Inferences) :-
    call_with_inference_limit(Goal, Inferences, Result),
    (   Result == inference_limit_exceeded
    ->  throw(error(resource_error(inferences), context(limited_call/2, _)))
    ;   true
    ).
