:- use_module(hestia_tests(testing)).

:- begin_tests(people, [setup(thesis_house), cleanup(forget_sightings(ana))]).

test(default_room_when_unseen, Room-How == living_room-default) :-
    forget_sightings(ana),
    person_location(ana, Room, How).

test(seen_wins, [Room-How == kitchen-seen(100.0), cleanup(forget_sightings(ana))]) :-
    see_person(ana, kitchen, 100.0),
    person_location(ana, Room, How).

test(older_sighting_ignored, [Room == bedroom, cleanup(forget_sightings(ana))]) :-
    see_person(ana, bedroom, 200),
    see_person(ana, kitchen, 100),
    person_location(ana, Room, _).

test(one_sighting_per_person, [N == 1, cleanup(forget_sightings(ana))]) :-
    see_person(ana, bedroom, 200),
    see_person(ana, kitchen, 300),
    aggregate_all(count, person_seen(ana, _, _), N).

test(unknown_person, error(existence_error(person, bob))) :-
    see_person(bob, kitchen, 1).

test(unknown_room, error(existence_error(node, attic))) :-
    see_person(ana, attic, 1).

test(location_unknown_person, error(existence_error(person, bob))) :-
    person_location(bob, _, _).

:- end_tests(people).
