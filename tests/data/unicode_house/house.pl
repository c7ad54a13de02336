% A tiny house whose names are not ASCII, for the end-to-end tests of
% pictures (names drawn as written), tables (aligned by display width) and
% people (display names). Map frame as everywhere: REP-103, metres.
map('map.yaml').

room(salón).
room(cocina).
room('baño').
door(puerta_ñ).
door(puerta_b).

connection(cocina, puerta_ñ, east, 200).
connection(puerta_ñ, salón, east, 200).
connection(salón, puerta_b, east, 200).
connection(puerta_b, 'baño', east, 200).

waypoint(cocina,    1.0, 1.5, 0.0).
waypoint(puerta_ñ,  2.5, 1.5, 0.0).
waypoint(salón,     4.0, 2.2, 0.0).
waypoint(puerta_b,  5.5, 1.5, 0.0).
waypoint('baño',    7.0, 1.5, 0.0).

person(maria, "María").
person(jose, "José Núñez").
default_room(maria, salón).
