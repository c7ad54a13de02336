:- module(house_test_messages,
          [ error_text/2,               % +Error, -Text
            unsafe_message/2,           % +Error, -Message
            unknown_predicate_text/2,   % +PI, -Text
            visible_predicate/1,        % ?Name/Arity
            value_text/2,               % +Value, -Text
            value_text_named/3,         % +Term, +VariableNames, -Text
            bindings_text/2             % +Pairs, -Text
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(yall)).
:- use_module(topology).
:- use_module(host, [message_text/2]).

/** <module> How house tests word what they find

Shared by the reader (house_test_reader.pl: a goal that is not allowed,
a set-up action that names an unknown door) and the runner
(house_tests.pl: what was expected and what was got).

```
?- error_text(error(existence_error(node, bathrom), _), T).
T = "unknown node 'bathrom'".
```
*/

unsafe_message(E, Message) :-
    (   E = error(permission_error(call, sandboxed, G), context(_, Undecided)),
        string(Undecided)               % limited_call:check_read_only/2's timeout
    ->  goal_pi_text(G, PI),
        format(string(Why), "~w: ~w", [PI, Undecided])
    ;   E = error(permission_error(call, sandboxed, G), _)
    ->  goal_pi_text(G, PI),
        format(string(Why), "~w may have side effects", [PI])
    ;   E = error(permission_error(modify, database, G), _)
    ->  goal_pi_text(G, PI),
        format(string(Why), "~w changes the knowledge base", [PI])
    ;   E = error(existence_error(procedure, PI0), _)
    ->  unknown_predicate_text(PI0, Why)
    ;   error_text(E, Why)
    ),
    (   E = error(existence_error(procedure, _), _)
    ->  format(string(Message), "~w", [Why])
    ;   format(string(Message), "not allowed: ~w; house tests may only read the knowledge base \c
                                 (no files, shell, halt or changes: set doors, hazards, sightings \c
                                 and the time with the test's options)", [Why])
    ).

goal_pi_text(G, Text) :-
    strip_module(G, _, P),
    (   callable(P) -> functor(P, N, A), format(string(Text), "~w/~w", [N, A])
    ;   format(string(Text), "~q", [P])
    ).

%!  unknown_predicate_text(+PI, -Text) is det.
%
%   Text says that the predicate PI (Name/Arity, possibly module
%   qualified, or a goal) is unknown and suggests the closest visible
%   predicates by name ("unknown predicate rout/3; did you mean
%   route/3?"), or the same name with another arity. Shared by the house
%   tests and the console.

unknown_predicate_text(PI0, Text) :-
    strip_module(PI0, _, PI1),
    (   PI1 = _/_ -> PI = PI1
    ;   callable(PI1) -> functor(PI1, N1, A1), PI = N1/A1
    ;   PI = PI1
    ),
    (   PI = Name/Arity, atom(Name)
    ->  findall(K, ( visible_predicate(K/_), K \== Name ), Ks0),
        sort(Ks0, Ks),
        topology:closest_names(Name, Ks, 3, Close),
        findall(C/CA, ( member(C, Close),
                        findall(A1, visible_predicate(C/A1), As0),
                        sort(As0, As),
                        member(CA, As) ),
                Cands0),
        (   visible_predicate(Name/Other), Other \== Arity
        ->  format(string(Text), "unknown predicate ~w/~w, but ~w/~w exists: check the number of arguments",
                   [Name, Arity, Name, Other])
        ;   Cands0 = [_|_]
        ->  maplist([P, S]>>format(string(S), "~w", [P]), Cands0, CandTexts),
            atomic_list_concat(CandTexts, ', ', CT),
            format(string(Text), "unknown predicate ~w/~w; did you mean ~w?", [Name, Arity, CT])
        ;   format(string(Text), "unknown predicate ~w/~w: docs/house-tests.md lists the \c
                                  knowledge base's predicates", [Name, Arity])
        )
    ;   format(string(Text), "unknown predicate ~q", [PI])
    ).

%!  visible_predicate(?PI) is nondet.
%
%   PI is Name/Arity of a predicate that a test body or a console goal
%   can call by name: the knowledge base's exports (they are imported
%   into user) and user's own, without system ($) names.

visible_predicate(Name/Arity) :-
    current_predicate(user:Name/Arity),
    \+ sub_atom(Name, 0, _, _, $).

% Errors as the CLI words them ("unknown node 'bathrom'; did you mean
% bathroom?"), else as SWI-Prolog prints them.
error_text(error(existence_error(Kind, Name), context(_, Msg)), Text) :-
    string(Msg), memberchk(Kind, [node, door, person, task, hazard]),
    !,
    format(string(Text), "unknown ~w '~w'; ~w", [Kind, Name, Msg]).
error_text(error(existence_error(Kind, Name), _), Text) :-
    memberchk(Kind, [node, door, person, task, hazard]),
    !,
    format(string(Text), "unknown ~w '~w'", [Kind, Name]).
error_text(error(domain_error(time, T), _), Text) :-
    !,
    format(string(Text), "~q is not a time: write \"2026-12-14T09:00\" (UTC), date(2026,12,14)-(9:00) \c
                          or seconds since the epoch", [T]).
error_text(error(domain_error(door_state, S), _), Text) :-
    !,
    format(string(Text), "~q is not a door state: write open, closed or unknown", [S]).
error_text(error(domain_error(hazard_shape, S), _), Text) :-
    !,
    format(string(Text), "~q is not a hazard shape: write circle(X, Y, Radius) or \c
                          polygon([point(X, Y), ...]), in metres", [S]).
error_text(E, Text) :-
    E \= error(_, _),
    !,
    value_text(E, ET),
    format(string(Text), "~w (thrown, not an error(Formal, Context) term)", [ET]).
error_text(E, Text) :-
    message_text(E, T0),
    split_string(T0, "", "\n ", [Text]).

value_text(V, Text) :-
    copy_term(V, C),
    numbervars(C, 0, _, [singletons(true)]),
    format(string(Text0), "~W", [C, [quoted(true), numbervars(true), max_depth(25),
                                     spacing(next_argument), portray(true)]]),
    shortened(Text0, Text).

% A report line stays readable: a value of thousands of characters (a
% generated atom) is cut, saying how long it was.
shortened(Text0, Text) :-
    max_value_chars(Max),
    string_length(Text0, Len),
    (   Len =< Max
    ->  Text = Text0
    ;   sub_string(Text0, 0, Max, _, Head),
        format(string(Text), "~w... (~D characters)", [Head, Len])
    ).

max_value_chars(200).

% Term printed with the test's variable names.
value_text_named(T, Vars, Text) :-
    format(string(Text), "~W", [T, [quoted(true), variable_names(Vars), max_depth(25),
                                    spacing(next_argument)]]).

bindings_text(Pairs, Text) :-
    maplist([N=V, S]>>( value_text(V, VT), format(string(S), "~w = ~w", [N, VT]) ), Pairs, Parts),
    atomic_list_concat(Parts, ', ', A),
    atom_string(A, Text).
