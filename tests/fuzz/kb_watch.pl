:- module(fuzz_kb_watch,
          [ watch_dynamic/0,
            kb_generation/1,            % -Generation
            kb_clauses_hash/1           % -Hash
          ]).
:- use_module(library(aggregate)).

/** <module> A cheap "did this input change the knowledge base?" for fuzzing

The fuzz targets (tests/fuzz, docs/fuzzing.md) check after every input
that the knowledge base is as before. Comparing its content costs
several queries; this module gives the fast first test: the largest
`last_modified_generation` over every dynamic predicate of Hestia's
modules. SWI-Prolog sets a predicate's last-modified generation to the
database's current generation, which only grows, on every assert,
retract, erase, abolish and committed transaction that touches it, so an
unchanged maximum means no clause of any of them was added or removed.
When it moved, kb_clauses_hash/1 compares what they hold.

```
?- watch_dynamic, kb_generation(G0), assertz(doors:state(d, open)),
   kb_generation(G1), G1 > G0.
```
*/

:- dynamic watched/1.

%!  watch_dynamic is det.
%
%   Watch every dynamic predicate defined (not imported) in a module of
%   class user (Hestia's rule modules, user, prolog), except thread-local
%   ones (per-thread scratch tables, not the knowledge base), multifile
%   ones (hooks such as user:term_expansion/2 and user:message_hook/3,
%   which a library extends when a goal first autoloads it: a program
%   change that library(sandbox) allows, not a change of the knowledge
%   base, whose predicates are not multifile) and this module's own
%   list.

watch_dynamic :-
    retractall(watched(_)),
    forall(( module_property(M, class(user)),
             M \== fuzz_kb_watch,
             current_predicate(M:N/A),
             functor(H, N, A),
             predicate_property(M:H, dynamic),
             \+ predicate_property(M:H, imported_from(_)),
             \+ predicate_property(M:H, thread_local),
             \+ predicate_property(M:H, multifile) ),
           assertz(watched(M:H))).

%!  kb_generation(-Generation) is det.
%
%   The largest last-modified generation of a watched predicate (0 if
%   none was modified since the engine started from its saved state).

kb_generation(G) :-
    aggregate_all(max(G0), ( watched(P), predicate_property(P, last_modified_generation(G0)) ), G1),
    (   G1 == -inf -> G = 0 ; G = G1 ).

%!  kb_clauses_hash(-Hash) is det.
%
%   For every watched predicate that has clauses, `Module:Name/Arity=SHA1`
%   of its clauses in database order, joined by `;` (an atom): equal when
%   nothing changed, and a broken promise's message can name the
%   predicates that did (fuzz_support.cpp, kb_change()).

kb_clauses_hash(Hash) :-
    findall(Text,
            ( watched(P),
              findall(B, clause(P, B), Clauses),
              Clauses \== [],
              P = M:H, functor(H, N, A),
              variant_sha1(P-Clauses, Sha),
              format(atom(Text), "~w:~w/~w=~w", [M, N, A, Sha]) ),
            Texts),
    atomic_list_concat(Texts, ';', Hash).
