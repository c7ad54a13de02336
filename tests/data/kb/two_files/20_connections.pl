% A house split over two files (loaded in name order): the connections.
connection(hall, study_door, north, 3).
connection(study_door, study, north, 2).
