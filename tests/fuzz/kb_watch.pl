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
%   ones (per-thread scratch tables, not the knowledge base) and this
%   module's own list.

watch_dynamic :-
    retractall(watched(_)),
    forall(( module_property(M, class(user)),
             M \== fuzz_kb_watch,
             current_predicate(M:N/A),
             functor(H, N, A),
             predicate_property(M:H, dynamic),
             \+ predicate_property(M:H, imported_from(_)),
             \+ predicate_property(M:H, thread_local) ),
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
%   A SHA-1 (as an atom) of the clauses of every watched predicate, in
%   database order.

kb_clauses_hash(Hash) :-
    findall(P-Clauses, ( watched(P), findall(P-B, clause(P, B), Clauses) ), All),
    variant_sha1(All, Hash).
