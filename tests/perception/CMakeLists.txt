add_subdirectory(pcd)
add_subdirectory(scene)
add_subdirectory(people)
