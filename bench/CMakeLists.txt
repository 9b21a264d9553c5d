# Google Benchmark executables (not registered with CTest); run them from build/bench/.
find_package(benchmark REQUIRED)

# sylva_bench(rays_bench) builds rays_bench.cpp into ${CMAKE_BINARY_DIR}/bench/rays_bench.
function(sylva_bench name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE sylva::drive sylva::study sylva::sim sylva::scenes benchmark::benchmark)
  sylva_target_options(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
endfunction()

sylva_bench(scene_bench)
sylva_bench(world_bench)
sylva_bench(rays_bench)
sylva_bench(flight_bench)
sylva_bench(lidar_bench)
sylva_bench(camera_bench)
sylva_bench(lio_bench)
target_compile_definitions(lio_bench PRIVATE SYLVA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
sylva_bench(sweep_bench)
target_compile_definitions(sweep_bench PRIVATE SYLVA_CLI="$<TARGET_FILE:sylva>")
add_dependencies(sweep_bench sylva)
