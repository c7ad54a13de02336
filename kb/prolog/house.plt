:- use_module(hestia_tests(testing)).

:- begin_tests(house).

% Every predicate the schema lists is a dynamic predicate of module house
% and is exported, so loader, rules and docs agree.
test(schema_predicates_dynamic, fail) :-
    fact_schema(Head, _),
    functor(Head, N, A),
    functor(G, N, A),
    \+ predicate_property(house:G, dynamic).

test(schema_exported, fail) :-
    fact_schema(Head, _),
    functor(Head, N, A),
    module_property(house, exports(Exports)),
    \+ memberchk(N/A, Exports).

test(schema_types_known, fail) :-
    fact_schema(Head, _),
    Head =.. [_|Types],
    member(T, Types),
    \+ fact_type(T).

:- end_tests(house).
