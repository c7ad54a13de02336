% A house split over two files (loaded in name order): the nodes.
room(hall).
room(study).
door(study_door).
waypoint(hall, 0.0, 0.0, 1.5708).
waypoint(study_door, 0.0, 1.0, 1.5708).
waypoint(study, 0.0, 2.5, 1.5708).
