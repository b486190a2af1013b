# Modules bottom to top; a module may only depend on modules listed before it.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(search)
add_subdirectory(sensor)
add_subdirectory(segmentation)
add_subdirectory(evaluation)
add_subdirectory(polygon)
add_subdirectory(registration)
