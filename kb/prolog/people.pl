:- module(people,
          [ person_seen/3,              % ?Person, ?Room, ?Time
            see_person/3,               % +Person, +Room, +Time
            check_sighting/3,           % +Person, +Room, +Time
            forget_sightings/1,         % +Person
            person_location/3,          % +Person, -Room, -How
            enroll_person/2,            % +Person, +Name
            forget_person/1,            % +Person
            enrolled_person/2,          % ?Person, ?Name
            clear_people_state/0,
            people_state_snapshot/1,    % -Snapshot
            restore_people_state/1      % +Snapshot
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
:- dynamic enrolled/2.                  % enrolled(Id, Name): house:person/2 added by enroll_person/2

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

%!  enroll_person(+Person, +Name) is det.
%
%   Make Person (an atom, as the facts name people) known with Name (a
%   string), as an enrolment does: house:person(Person, Name) is added
%   unless the facts already declare Person; enrolling again renames an
%   enrolled person. The C++ knowledge base calls this after the state
%   store has committed the enrolment.
%
%   @error type_error(atom, Person), type_error(text, Name).

enroll_person(Person, Name) :-
    must_be(atom, Person),
    must_be(text, Name),
    (   enrolled(Person, _)
    ->  transaction(( retract(enrolled(Person, Old)),
                      retractall(house:person(Person, Old)),
                      assertz(house:person(Person, Name)),
                      assertz(enrolled(Person, Name)) ))
    ;   house:person(Person, _)
    ->  true
    ;   transaction(( assertz(house:person(Person, Name)),
                      assertz(enrolled(Person, Name)) ))
    ).

%!  forget_person(+Person) is det.
%
%   Forget Person's sightings and, if an enrolment made Person known,
%   the person itself. A person declared by the facts stays declared
%   (the facts are the caretaker's).
%
%   @error type_error(atom, Person).

forget_person(Person) :-
    must_be(atom, Person),
    transaction(( retractall(person_seen(Person, _, _)),
                  forall(retract(enrolled(Person, Name)),
                         retractall(house:person(Person, Name))) )).

%!  enrolled_person(?Person, ?Name) is nondet.
%
%   Person is known because of an enrolment (not because the facts
%   declare it), with Name.

enrolled_person(Person, Name) :-
    enrolled(Person, Name).

                 /*******************************
                 *        ROBOT-SET STATE       *
                 *******************************/

%!  clear_people_state is det.
%
%   Forget every sighting and every enrolled person; the people the
%   facts declare stay.

clear_people_state :-
    transaction(( retractall(person_seen(_, _, _)),
                  forall(retract(enrolled(P, N)), retractall(house:person(P, N))) )).

%!  people_state_snapshot(-Snapshot) is det.
%
%   Snapshot holds the sightings and the enrolled people, for
%   restore_people_state/1.

people_state_snapshot(people(Seen, Enrolled)) :-
    findall(person_seen(P, R, T), person_seen(P, R, T), Seen),
    findall(P-N, enrolled(P, N), Enrolled).

%!  restore_people_state(+Snapshot) is det.
%
%   Sightings and enrolled people become those of Snapshot.
%
%   @error type_error(people_state_snapshot, S) for another term.

restore_people_state(Snapshot) :-
    (   nonvar(Snapshot), Snapshot = people(Seen, Enrolled)
    ->  transaction(( clear_people_state,
                      forall(member(P-N, Enrolled), enroll_person(P, N)),
                      forall(member(C, Seen), assertz(C)) ))
    ;   type_error(people_state_snapshot, Snapshot)
    ).
