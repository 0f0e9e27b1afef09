add_subdirectory(vehicle)
add_subdirectory(output)
add_subdirectory(paper)
