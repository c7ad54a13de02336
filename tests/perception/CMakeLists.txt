add_subdirectory(pcd)
add_subdirectory(image)
add_subdirectory(scene)
add_subdirectory(people)
