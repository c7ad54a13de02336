:- module(limited_call,
          [ limited_call/2,             % :Goal, +Limits
            limited_query/2,            % :Goal, +Limits
            check_read_only/1,          % :Goal
            check_read_only/2,          % :Goal, +Seconds
            read_only_goal/1            % +Goal
          ]).
:- use_module(library(error)).
:- use_module(library(sandbox)).
:- use_module(library(time)).

/** <module> Running an untrusted goal under limits

A goal typed at the console, given to `hestia query` or written in a
house test runs here: in a thread of its own, under a wall-time, an
inference and a stack limit that it cannot escape by catching
exceptions, and, when asked, only if it is read-only (library(sandbox)
plus a ban on any database change).

```
?- limited_call(between(1, inf, _), limits(0.5, 0, false)).
ERROR: Time limit exceeded
```
*/

%!  limited_call(:Goal, +Limits) is nondet.
%
%   Call Goal under Limits, a term limits(Seconds, Inferences, Sandbox)
%   or limits(Seconds, Inferences, Sandbox, StackBytes): Seconds of wall
%   time that Goal may spend running, in total over its solutions and
%   the backtracking into it (0: none) -- the time the caller takes
%   before asking for the next solution (a user reading an answer before
%   typing `;`) does not count, since the worker is idle then --, at
%   most Inferences (0: none),
%   at most StackBytes of Prolog stacks (limits/3: 256 MB), and if
%   Sandbox is `true`, only when library(sandbox) finds Goal free of side
%   effects (no files, shell, assert, halt, ...). limits(Seconds,
%   Inferences, Sandbox, StackBytes, AnswerCells) also refuses a
%   solution (Goal with its bindings) larger than AnswerCells cells (0:
%   no limit; limits/3 and limits/4 have none), in the worker, before it
%   is copied to the caller: see limited_query/2.
%
%   Goal runs in a Prolog thread of its own, one solution at a time; the
%   caller waits for it with a timeout and checks its inference count,
%   so the limits hold even for a goal that catches every exception: on
%   a limit the thread is aborted (`'$aborted'` is re-thrown after any
%   catch/3 recovery, and the abort is repeated while the thread still
%   runs, which also stops a recovery that loops). Bindings come back as
%   copies (attributed variables lose their constraints). Output of Goal
%   is discarded and its input is empty (see silence_streams/1).
%
%   @error time_limit_exceeded when the time runs out.
%   @error resource_error(inferences) when the inferences run out.
%   @error resource_error(stack) (or another resource_error) when the
%   stacks run out.
%   @error resource_error(answer_size) when a solution is larger than
%   AnswerCells cells (limits/5).
%   @error permission_error(call, sandboxed, G) for an unsafe Goal.

:- meta_predicate limited_call(0, +).

limited_call(Goal, limits(Seconds, Inferences, Sandbox)) :-
    !,
    default_stack_limit(Stack),
    limited_call(Goal, limits(Seconds, Inferences, Sandbox, Stack, 0)).
limited_call(Goal, limits(Seconds, Inferences, Sandbox, Stack)) :-
    !,
    limited_call(Goal, limits(Seconds, Inferences, Sandbox, Stack, 0)).
limited_call(Goal, limits(Seconds, Inferences, Sandbox, Stack, Cells)) :-
    must_be(nonneg, Inferences),
    must_be(number, Seconds),
    must_be(nonneg, Stack),
    must_be(nonneg, Cells),
    (   Sandbox == true
    ->  check_read_only(Goal, Seconds)
    ;   true
    ),
    (   Seconds =:= 0, Inferences =:= 0, Stack =:= 0, Cells =:= 0
    ->  call(Goal)
    ;   threaded_call(Goal, Seconds, Inferences, Stack, Cells)
    ).

%!  limited_query(:Goal, +Limits) is nondet.
%
%   limited_call/2 for a goal whose answers the host copies out of
%   Prolog (the console, `hestia query`, POST /api/v1/query): Limits is
%   limits(Seconds, Inferences, Sandbox) as for limited_call/2, with the
%   default stack limit and an answer limit of max_answer_cells/1
%   (250 000 cells, 2 MB). A larger answer would be copied twice (to the
%   caller's thread, then out of Prolog) in time that no limit counts:
%   `length(L, 1000000)` took 1.6 s of CPU so before it was refused.
%
%   @error resource_error(answer_size) for a larger answer; and the
%   errors of limited_call/2.

:- meta_predicate limited_query(0, +).

limited_query(Goal, limits(Seconds, Inferences, Sandbox)) :-
    default_stack_limit(Stack),
    max_answer_cells(Cells),
    limited_call(Goal, limits(Seconds, Inferences, Sandbox, Stack, Cells)).

%!  check_read_only(:Goal) is det.
%!  check_read_only(:Goal, +Seconds) is det.
%
%   Succeeds if Goal only reads the knowledge base, the test that
%   limited_call/2 applies to a sandboxed goal: library(sandbox) finds
%   it free of side effects (files, shell, halt, ...) and it names no
%   database change anywhere. For callers that run Goal later, or
%   inside code of their own, under limited_call/2 without the sandbox.
%
%   library(sandbox)'s analysis runs in a thread of its own under a
%   wall-time limit of Seconds (0 or less, and check_read_only/1:
%   sandbox_check_seconds/1, 2 s; limited_call/2: the goal's own time
%   limit), because it does not
%   always end: in SWI-Prolog 9.0.4, safe_goal/1 of a format/1,2,3 call
%   whose format text is only partly given (`format("~w"*[X])`,
%   `format([0'a|T], [])`) enumerates code lists for ever, counting no
%   inferences (fuzz finding 15, docs/fuzzing.md). Such a format text
%   written in Goal itself is refused at once with an instantiation
%   error; one inside a predicate that Goal calls (a house test's
%   helper) is refused when the time runs out. A goal whose safety is
%   not decided in time is not allowed.
%
%   @error permission_error(call, sandboxed, G) for an unsafe Goal, or
%   one whose check did not end within Seconds.
%   @error permission_error(modify, database, T) for a database change.
%   @error instantiation_error for a format text only partly given.

:- meta_predicate check_read_only(0), check_read_only(0, +).

check_read_only(Goal) :-
    sandbox_check_seconds(Seconds),
    check_read_only(Goal, Seconds).

check_read_only(Goal, Seconds0) :-
    must_be(number, Seconds0),
    (   Seconds0 > 0 -> Seconds = Seconds0 ; sandbox_check_seconds(Seconds) ),
    read_only_goal(Goal),
    format_text_given(Goal),
    bounded_safe_goal(Goal, Seconds).

sandbox_check_seconds(2).

% The format calls whose format text the sandbox would enumerate: the
% text of format/1 and format/2, the second argument of format/3.
format_text_given(Goal) :-
    (   sub_term(T, Goal),
        compound(T),
        format_text_of(T, Text),
        nonvar(Text),
        \+ ground(Text)
    ->  functor(T, Name, Arity),
        format(string(Msg), "the format text ~p is only partly given; write it out in full", [Text]),
        throw(error(instantiation_error, context(system:Name/Arity, Msg)))
    ;   true
    ).

format_text_of(format(Text), Text).
format_text_of(format(Text, _), Text).
format_text_of(format(_, Text, _), Text).

% safe_goal/1 in a worker thread (threaded_call/5: the caller's deadline,
% then abort), so that an analysis that does not end is stopped.
bounded_safe_goal(Goal, Seconds) :-
    default_stack_limit(Stack),
    catch(once(threaded_call(safe_goal(Goal), Seconds, 0, Stack, 0)),
          time_limit_exceeded,
          (   format(string(Msg), "library(sandbox) could not tell within ~w s whether it is safe", [Seconds]),
              throw(error(permission_error(call, sandboxed, Goal), context(limited_call/2, Msg)))
          )).

default_stack_limit(268435456).

% How often the waiting caller checks the deadline and the worker's
% inference count.
poll_interval(0.05).

threaded_call(Goal, Seconds, Inferences, Stack, Cells) :-
    (   Seconds > 0
    ->  get_time(Now),
        Deadline is Now + Seconds
    ;   Deadline = inf
    ),
    setup_call_cleanup(
        start_worker(Goal, Inferences, Stack, Cells, W),
        answers(W, Goal, Deadline, Inferences),
        stop_worker(W)).

% Two queues per call: In (caller to worker: next, stop) and Out (worker
% to caller: sol(Goal, Det), done, error(E)).
start_worker(Goal, Inferences, Stack, Cells, worker(Id, In, Out)) :-
    message_queue_create(In),
    message_queue_create(Out),
    (   Stack > 0 -> Opts = [stack_limit(Stack)] ; Opts = [] ),
    thread_create(worker(Goal, Inferences, Cells, In, Out), Id, Opts).

% The worker: each solution is sent as sol(Goal, Det), Det bound to
% `true` when it was the last; the caller answers `next` (backtrack) or
% `stop`. The end is `done` or error(E).
% Its last act is `ended` (not after an abort): from then on a join
% waits only for the thread to exit.
worker(Goal, Inferences, Cells, In, Out) :-
    catch(setup_call_cleanup(
              silence_streams(Streams),
              worker_solutions(Goal, Inferences, Cells, In, Out),
              close_streams(Streams)),
          E,
          catch(thread_send_message(Out, error(E)), _, true)),
    catch(thread_send_message(Out, ended), _, true).

% A goal's output would mix with the host's (and break its JSON), and
% its reads would take the host's input: in the worker, current and user
% streams are a null stream (output, dropped) and an empty string (input).
% The thread's own streams are put back before the two are closed: SWI-
% Prolog 9.0.4 never frees a closed stream that is still a thread's
% user_input, user_output or user_error (about 560 bytes a query, every
% query, in `hestia serve`; docs/serve.md, "Memory").
silence_streams(silenced([Null, Empty], In0, Out0, Err0, Cur0, CurOut0)) :-
    once(stream_property(In0, alias(user_input))),
    once(stream_property(Out0, alias(user_output))),
    once(stream_property(Err0, alias(user_error))),
    current_input(Cur0),
    current_output(CurOut0),
    open_null_stream(Null),
    open_string("", Empty),
    set_input(Empty),
    set_output(Null),
    set_stream(Empty, alias(user_input)),
    set_stream(Null, alias(user_output)),
    set_stream(Null, alias(user_error)).

close_streams(silenced(Streams, In0, Out0, Err0, Cur0, CurOut0)) :-
    set_stream(In0, alias(user_input)),
    set_stream(Out0, alias(user_output)),
    set_stream(Err0, alias(user_error)),
    set_input(Cur0),
    set_output(CurOut0),
    forall(member(S, Streams), close(S, [force(true)])).

% A goal may catch the inference limit's exception and go on: so the
% worker also compares its own inference count with the limit after
% each solution and at the end.
worker_solutions(Goal, Inferences, Cells, In, Out) :-
    statistics(inferences, I0),
    (   call_cleanup(inference_limited(Goal, Inferences), Det = true),
        check_inferences(I0, Inferences),
        check_answer_size(Goal, Cells),
        thread_send_message(Out, sol(Goal, Det)),
        thread_get_message(In, Cmd),
        Cmd == stop
    ->  true
    ;   check_inferences(I0, Inferences),
        thread_send_message(Out, done)
    ).

% A solution's size in cells (term_size/2: 3 000 000 for a list of a
% million variables, measured in 0.03 s), refused above the limit.
check_answer_size(_, 0) :- !.
check_answer_size(Goal, Max) :-
    term_size(Goal, Cells),
    (   Cells > Max
    ->  throw(error(resource_error(answer_size),
                    context(limited_call/2, answer_cells(Cells, Max))))
    ;   true
    ).

max_answer_cells(250000).

check_inferences(_, 0) :- !.
check_inferences(I0, Inferences) :-
    statistics(inferences, I),
    (   I - I0 >= Inferences
    ->  throw(error(resource_error(inferences), context(limited_call/2, _)))
    ;   true
    ).

answers(W, Goal, Deadline, Inferences) :-
    wait_answer(W, Deadline, Inferences, Answer),
    (   Answer = sol(Copy, Det)
    ->  get_time(Delivered),
        (   Det == true
        ->  Goal = Copy
        ;   Goal = Copy
        ;   W = worker(_, In, _),
            resumed_deadline(Deadline, Delivered, Deadline1),
            thread_send_message(In, next),
            answers(W, Goal, Deadline1, Inferences)
        )
    ;   Answer == done
    ->  fail
    ;   Answer = error(E),
        throw(E)
    ).

% The worker waited for `next` since the solution was delivered: that
% pause is the caller's, not the goal's, so the deadline moves by it.
resumed_deadline(inf, _, inf) :- !.
resumed_deadline(Deadline, Delivered, Deadline1) :-
    get_time(Now),
    Deadline1 is Deadline + max(0.0, Now - Delivered).

% Wait for the worker's next message, polling so that the deadline and
% the worker's inference count are checked while it computes.
wait_answer(W, Deadline, Inferences, Answer) :-
    W = worker(Id, _, Out),
    poll_interval(Poll),
    get_time(Now),
    (   Deadline == inf
    ->  Wait = Poll
    ;   Wait is max(0.0, min(Poll, Deadline - Now))
    ),
    (   Deadline \== inf,
        Now >= Deadline
    ->  kill_worker(W),
        throw(time_limit_exceeded)
    ;   thread_get_message(Out, A, [timeout(Wait)])
    ->  Answer = A
    ;   get_time(T1),
        Deadline \== inf,
        T1 >= Deadline
    ->  kill_worker(W),
        throw(time_limit_exceeded)
    ;   Inferences > 0,
        catch(thread_statistics(Id, inferences, N), _, fail),
        N > Inferences + 1000
    ->  kill_worker(W),
        throw(error(resource_error(inferences), context(limited_call/2, _)))
    ;   wait_answer(W, Deadline, Inferences, Answer)
    ).

% Abort the worker (`'$aborted'` is re-thrown after any catch/3
% recovery; a recovery that loops needs another abort, so they are
% repeated). A worker busy in a long C builtin (a huge format/2 column)
% sees the signal only when the builtin returns: after kill_rounds/1
% the caller goes on and a detached reaper thread keeps aborting the
% worker until it ends, then joins it and frees its queues.
kill_worker(W) :-
    kill_rounds(N),
    ignore(abort_until_ended(W, N, 0.025)).

abort_until_ended(W, N, Pause) :-
    W = worker(Id, _, _),
    (   worker_ended(Id)
    ->  true
    ;   N =< 0
    ->  fail
    ;   catch(thread_signal(Id, abort), _, true),
        ignore(await_end(Id, Pause)),
        N1 is N - 1,
        abort_until_ended(W, N1, Pause)
    ),
    !.

kill_rounds(8).

worker_ended(Id) :-
    catch(thread_property(Id, status(S)), _, fail),
    S \== running.

% Wait up to Secs for the worker to end.
await_end(Id, Secs) :-
    get_time(T0),
    Deadline is T0 + Secs,
    await_end_(Id, Deadline).

await_end_(Id, Deadline) :-
    (   worker_ended(Id)
    ->  true
    ;   get_time(T),
        T < Deadline
    ->  sleep(0.001),
        await_end_(Id, Deadline)
    ;   fail
    ).

% A worker that answers `stop` with `ended` (within 0.1 s) is joined
% at once: waiting for `ended` instead of polling the thread's status
% (1 ms sleeps) saves a millisecond or more on every limited goal.
stop_worker(W) :-
    W = worker(Id, In, Out),
    (   worker_ended(Id)
    ->  release_worker(W)
    ;   catch(thread_send_message(In, stop), _, true),
        thread_get_message(Out, ended, [timeout(0.1)])
    ->  release_worker(W)
    ;   worker_ended(Id)
    ->  release_worker(W)
    ;   thread_create(reap(W), _, [detached(true)])
    ).

release_worker(worker(Id, In, Out)) :-
    thread_join(Id, _),
    message_queue_destroy(In),
    message_queue_destroy(Out).

reap(W) :-
    (   abort_until_ended(W, 1000000, 0.05)
    ->  release_worker(W)
    ;   true
    ).

%!  read_only_goal(+Goal) is det.
%
%   Succeeds if Goal names no database change anywhere in it (assert,
%   retract, flags, global variables, loading code, ...): the part of
%   check_read_only/1 that needs no module, for checking a clause body
%   before its predicate exists.
%
%   @error permission_error(modify, database, T) naming the change.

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
% Loading code changes the program (library(sandbox) allows libraries).
database_change(use_module, 1).
database_change(use_module, 2).
database_change(ensure_loaded, 1).

inference_limited(Goal, 0) :-
    !,
    call(Goal).
inference_limited(Goal, Inferences) :-
    call_with_inference_limit(Goal, Inferences, Result),
    (   Result == inference_limit_exceeded
    ->  throw(error(resource_error(inferences), context(limited_call/2, _)))
    ;   true
    ).
