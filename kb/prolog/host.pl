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
%   Call Goal under Limits, a term limits(Seconds, Inferences, Sandbox)
%   or limits(Seconds, Inferences, Sandbox, StackBytes): Seconds of time
%   spent computing solutions of Goal, summed over the first solution
%   and every backtrack into it (0: none), at most Inferences (0: none),
%   at most StackBytes of Prolog stacks (limits/3: 256 MB), and if
%   Sandbox is `true`, only when library(sandbox) finds Goal free of side
%   effects (no files, shell, assert, halt, ...).
%
%   Goal runs in a Prolog thread of its own, one solution at a time; the
%   caller waits for it with a timeout and checks its inference count,
%   so the limits hold even for a goal that catches every exception: on
%   a limit the thread is aborted (`'$aborted'` is re-thrown after any
%   catch/3 recovery, and the abort is repeated while the thread still
%   runs, which also stops a recovery that loops). Bindings come back as
%   copies (attributed variables lose their constraints).
%
%   @error time_limit_exceeded when the time runs out.
%   @error resource_error(inferences) when the inferences run out.
%   @error resource_error(stack) (or another resource_error) when the
%   stacks run out.
%   @error permission_error(call, sandboxed, G) for an unsafe Goal.

:- meta_predicate limited_call(0, +).

limited_call(Goal, limits(Seconds, Inferences, Sandbox)) :-
    !,
    default_stack_limit(Stack),
    limited_call(Goal, limits(Seconds, Inferences, Sandbox, Stack)).
limited_call(Goal, limits(Seconds, Inferences, Sandbox, Stack)) :-
    must_be(nonneg, Inferences),
    must_be(number, Seconds),
    must_be(nonneg, Stack),
    (   Sandbox == true
    ->  read_only_goal(Goal),
        safe_goal(Goal)
    ;   true
    ),
    (   Seconds =:= 0, Inferences =:= 0, Stack =:= 0
    ->  call(Goal)
    ;   threaded_call(Goal, Seconds, Inferences, Stack)
    ).

default_stack_limit(268435456).

% How often the waiting caller checks the worker's inference count, and
% how long it waits after each abort before aborting again.
poll_interval(0.05).
abort_rounds(40).

threaded_call(Goal, Seconds, Inferences, Stack) :-
    (   Seconds > 0 -> Budget0 = Seconds ; Budget0 = inf ),
    setup_call_cleanup(
        start_worker(Goal, Inferences, Stack, W),
        answers(W, Goal, Budget0, Inferences),
        stop_worker(W)).

start_worker(Goal, Inferences, Stack, worker(Id, In)) :-
    message_queue_create(In),
    thread_self(Me),
    (   Stack > 0 -> Opts = [stack_limit(Stack)] ; Opts = [] ),
    thread_create(worker(Goal, Inferences, Me, In), Id, Opts).

% The worker: each solution is sent as sol(Goal, Det), Det bound to
% `true` when it was the last; the caller answers
% `next` (backtrack) or `stop`. The end is done(Id) or error(Id, E).
worker(Goal, Inferences, Parent, In) :-
    thread_self(Me),
    catch(worker_solutions(Goal, Inferences, Parent, In, Me), E,
          thread_send_message(Parent, hestia_limited(Me, error(E)))).

worker_solutions(Goal, Inferences, Parent, In, Me) :-
    (   call_cleanup(inference_limited(Goal, Inferences), Det = true),
        thread_send_message(Parent, hestia_limited(Me, sol(Goal, Det))),
        thread_get_message(In, Cmd),
        Cmd == stop
    ->  true
    ;   thread_send_message(Parent, hestia_limited(Me, done))
    ).

answers(W, Goal, Budget0, Inferences) :-
    wait_answer(W, Budget0, Inferences, Answer, Budget1),
    (   Answer = sol(Copy, Det)
    ->  (   Det == true
        ->  Goal = Copy
        ;   Goal = Copy
        ;   W = worker(_, In),
            thread_send_message(In, next),
            answers(W, Goal, Budget1, Inferences)
        )
    ;   Answer == done
    ->  fail
    ;   Answer = error(E),
        throw(E)
    ).

% Wait for the worker's next message, polling so that the inference
% count is checked and the time budget is charged only while waiting.
wait_answer(W, Budget0, Inferences, Answer, Budget) :-
    W = worker(Id, _),
    poll_interval(Poll),
    (   Budget0 == inf -> Wait = Poll ; Wait is max(0.0, min(Poll, Budget0)) ),
    get_time(T0),
    (   thread_self(Me),
        thread_get_message(Me, hestia_limited(Id, A), [timeout(Wait)])
    ->  get_time(T1),
        charge(Budget0, T1-T0, Budget),
        Answer = A
    ;   get_time(T1),
        charge(Budget0, T1-T0, Budget1),
        (   Budget1 \== inf, Budget1 =< 0
        ->  kill_worker(Id),
            throw(time_limit_exceeded)
        ;   Inferences > 0,
            catch(thread_statistics(Id, inferences, N), _, fail),
            N > Inferences + 1000
        ->  kill_worker(Id),
            throw(error(resource_error(inferences), context(limited_call/2, _)))
        ;   wait_answer(W, Budget1, Inferences, Answer, Budget)
        )
    ).

charge(inf, _, inf) :- !.
charge(B0, Elapsed, B) :- B is B0 - Elapsed.

% Abort the worker until it ends; its messages are dropped.
kill_worker(Id) :-
    abort_rounds(N),
    kill_worker(Id, N).

kill_worker(Id, N) :-
    (   worker_ended(Id)
    ->  true
    ;   N =< 0
    ->  true
    ;   catch(thread_signal(Id, abort), _, true),
        thread_self(Me),
        (   thread_get_message(Me, hestia_limited(Id, _), [timeout(0.05)])
        ->  true
        ;   true
        ),
        N1 is N - 1,
        kill_worker(Id, N1)
    ).

worker_ended(Id) :-
    catch(thread_property(Id, status(S)), _, fail),
    S \== running.

stop_worker(worker(Id, In)) :-
    (   worker_ended(Id)
    ->  true
    ;   catch(thread_send_message(In, stop), _, true),
        (   await_end(Id, 100)
        ->  true
        ;   kill_worker(Id)
        )
    ),
    (   worker_ended(Id)
    ->  thread_join(Id, _)
    ;   catch(thread_detach(Id), _, true)
    ),
    drain_messages(Id),
    message_queue_destroy(In).

% Wait up to N ms for the worker to end.
await_end(Id, N) :-
    (   worker_ended(Id)
    ->  true
    ;   N > 0,
        sleep(0.001),
        N1 is N - 1,
        await_end(Id, N1)
    ).

drain_messages(Id) :-
    thread_self(Me),
    (   thread_get_message(Me, hestia_limited(Id, _), [timeout(0)])
    ->  drain_messages(Id)
    ;   true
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
