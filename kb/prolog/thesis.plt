:- use_module(hestia_tests(testing)).

% The seven Execution Results of the thesis, section 4.4.4.1, as printed
% there (4.2 binds the cost to `D` in the print-out; its value is 400).

:- begin_tests(thesis, [setup(thesis_house), cleanup(reset_doors)]).

test(result_4_1_kitchen_bedroom,
     [ Path-Actions-Directions-Cost ==
       [kitchen, door_one, interior_corridor_one, corridor,
        interior_corridor_two, interior_corridor_three, door_four, bedroom]-
       [cd, cd, fc, fc, fc, cd, cd]-
       [east, east, east, east, east, south, south]-
       700 ]) :-
    goToFrom(kitchen, bedroom, Path, Actions, Directions, Cost).

test(result_4_2_kitchen_bathroom,
     [ Path-Actions-Directions-Cost ==
       [kitchen, door_one, interior_corridor_one, door_three, bathroom]-
       [cd, cd, cd, cd]-
       [east, east, south, south]-
       400 ]) :-
    goToFrom(kitchen, bathroom, Path, Actions, Directions, Cost).

test(result_4_3_kitchen_living_room,
     [ Path-Actions-Directions-Cost ==
       [kitchen, door_one, interior_corridor_one, corridor,
        interior_corridor_two, door_two, living_room]-
       [cd, cd, fc, fc, cd, cd]-
       [east, east, east, east, north, north]-
       600 ]) :-
    goToFrom(kitchen, living_room, Path, Actions, Directions, Cost).

test(result_4_4_bedroom_kitchen,
     [ Path-Actions-Directions-Cost ==
       [bedroom, door_four, interior_corridor_three, interior_corridor_two,
        corridor, interior_corridor_one, door_one, kitchen]-
       [cd, cd, fc, fc, fc, cd, cd]-
       [north, north, west, west, west, west, west]-
       700 ]) :-
    goToFrom(bedroom, kitchen, Path, Actions, Directions, Cost).

test(result_4_5_bathroom_kitchen,
     [ Path-Actions-Directions-Cost ==
       [bathroom, door_three, interior_corridor_one, door_one, kitchen]-
       [cd, cd, cd, cd]-
       [north, north, west, west]-
       400 ]) :-
    goToFrom(bathroom, kitchen, Path, Actions, Directions, Cost).

test(result_4_6_living_room_kitchen,
     [ Path-Actions-Directions-Cost ==
       [living_room, door_two, interior_corridor_two, corridor,
        interior_corridor_one, door_one, kitchen]-
       [cd, cd, fc, fc, cd, cd]-
       [south, south, west, west, west, west]-
       600 ]) :-
    goToFrom(living_room, kitchen, Path, Actions, Directions, Cost).

% Execution Result 4.7: closeDoor, goToFrom fails, openDoor, it succeeds.
test(result_4_7_closed_door, [cleanup(reset_doors)]) :-
    closeDoor(door_one),
    \+ goToFrom(living_room, kitchen, _, _, _, _),
    openDoor(door_one),
    goToFrom(living_room, kitchen, Path, Actions, Directions, Cost),
    assertion(Path == [living_room, door_two, interior_corridor_two, corridor,
                       interior_corridor_one, door_one, kitchen]),
    assertion(Actions == [cd, cd, fc, fc, cd, cd]),
    assertion(Directions == [south, south, west, west, west, west]),
    assertion(Cost == 600).

% "every node can be reached" (4.4.4.1): all 12 x 12 pairs have a route,
% and each reverse route has the same cost.
test(all_pairs_reachable, Count == 144) :-
    aggregate_all(count, goToFrom(_, _, _, _, _, _), Count).

test(reverse_same_cost, fail) :-
    goToFrom(A, B, _, _, _, C1),
    goToFrom(B, A, _, _, _, C2),
    C1 =\= C2.

test(self_route, Path-Actions-Cost == [kitchen]-[]-0) :-
    goToFrom(kitchen, kitchen, Path, Actions, _, Cost).

test(close_not_a_door, error(existence_error(door, kitchen))) :-
    closeDoor(kitchen).

:- end_tests(thesis).
