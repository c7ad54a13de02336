:- module(people,
          [ person_seen/3,              % ?Person, ?Room, ?Time
            see_person/3,               % +Person, +Room, +Time
            check_sighting/3,           % +Person, +Room, +Time
            forget_sightings/1,         % +Person
            person_location/3           % +Person, -Room, -How
          ]).
:- use_module(library(error)).
:- use_module(house).
:- use_module(topology).

/** <module> Where people are

Known people are caretaker facts (house:person/2, house:default_room/2).
Sightings come from perception through the state store: the last room
and time each person was seen. Times are seconds since the Unix epoch.

```
?- see_person(ana, kitchen, 1765000000.0), person_location(ana, Room, How).
Room = kitchen, How = seen(1765000000.0).
```
*/

:- dynamic person_seen/3.

%!  person_seen(?Person, ?Room, ?Time) is nondet.
%
%   Person was last seen in Room at Time. One fact per person.

%!  see_person(+Person, +Room, +Time) is det.
%
%   Record that Person was seen in Room at Time. An older sighting than
%   the one recorded is ignored.
%
%   @error existence_error(person, P) if P is not a declared person.
%   @error existence_error(node, Room) if Room is not a node.

see_person(Person, Room, Time) :-
    check_sighting(Person, Room, Time),
    (   person_seen(Person, _, T0), T0 > Time
    ->  true
    ;   transaction(( retractall(person_seen(Person, _, _)),
                      assertz(person_seen(Person, Room, Time)) ))
    ).

%!  check_sighting(+Person, +Room, +Time) is det.
%
%   Succeeds if see_person/3 would accept the sighting, else throws its
%   error. Changes nothing.

check_sighting(Person, Room, Time) :-
    must_be(atom, Person),
    (   house:person(Person, _) -> true ; existence_error(person, Person) ),
    must_be_node(Room),
    must_be(number, Time).

%!  forget_sightings(+Person) is det.
%
%   Remove every sighting of Person.

forget_sightings(Person) :-
    must_be(atom, Person),
    retractall(person_seen(Person, _, _)).

%!  person_location(+Person, -Room, -How) is semidet.
%
%   Room is where Person is thought to be: where they were last seen
%   (How = seen(Time)), else their default room (How = default). Fails
%   if neither is known.
%
%   @error existence_error(person, P) if P is not a declared person.

person_location(Person, Room, How) :-
    must_be(atom, Person),
    (   house:person(Person, _) -> true ; existence_error(person, Person) ),
    (   person_seen(Person, R, T)
    ->  Room = R, How = seen(T)
    ;   house:default_room(Person, R)
    ->  Room = R, How = default
    ).
