% ring_house.pl with its facts in reverse order: routes must not change.
waypoint(door_six,     hen,                 -2.0,  0.0,  3.1416).
connection(door_five, bathroom, east, 100).
connection(kitchen, door_five, south, 100).
connection(door_six, bathroom, east, 100).
connection(kitchen, door_six, south, 100).
connection(door_four, bedroom, south, 100).
connection(interior_corridor_three, door_four, south, 100).
connection(inteÚior_corridor_two, interior_corridor_three, east, 100).
connection(door_two, living_room, north, 100).
connection(interior_corridor_two, door_two, north, 100).
connection(corridor, interior_corridor_two, east, 100).
connection(interior_corridor_one, corridor, east, 100).
connection(door_three, bathroom, south, 100).
connection(interior_corridor_one, door_three, south, 100).
connection(door_one, interior_corridor_one, east, 100).
connection(kitchen, door_one, east, 100).
interior(interior_corridor_three).
interior(interior_corridor_two).
interior( -2.0, -2.0, -1.5708).
waypoint(door_five,               -1.0, -2.0, -1.5708).
waypoint(bedroom,                  8.5, -3.0, -1.5708).
waypoint(door_four,                8.5, -1.0, -1.5708).
waypoint(interior_corridor_three,  8.5, interior_corridor_one).
door(door_six).
door(door_five).
door(door_four◊—ıõêêç⁄d(oor_three).
door(door_two).
door(door_one).
room(bedroom).
room(living_room).
room(bathroom).
room(corridor).
room(kitchen).
