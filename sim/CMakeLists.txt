# The simulator, by job; each folder a library, arrows only downwards:
#   payload -> perturb -> sensors -> flight -> world -> scenes, msgs
add_subdirectory(world)
add_subdirectory(flight)
add_subdirectory(sensors)
add_subdirectory(perturb)
add_subdirectory(payload)

# All of the simulator, for programs and tests that use several of its parts.
add_library(sylva_sim INTERFACE)
add_library(sylva::sim ALIAS sylva_sim)
target_link_libraries(sylva_sim INTERFACE sylva::payload sylva::perturb sylva::sensors sylva::flight sylva::world)
