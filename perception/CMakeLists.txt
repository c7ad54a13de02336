# hestia::perception: point clouds and images in, observations out. Two
# parts with their own libraries, so PCL and OpenCV stay in few translation
# units and each is linked only where it is used:
#   scene/   hazards, door states and objects from point clouds (PCL)
#   people/  face enrolment and recognition (OpenCV)
# and pcd/, the PCD header check scene/ and navigation's read_pcd share,
# and image/, the image header check people/ and navigation's maps share.
# Neither part depends on the knowledge base: the controller turns their
# observations into facts through the state store.
add_subdirectory(pcd)
add_subdirectory(image)
add_subdirectory(scene)
add_subdirectory(people)
