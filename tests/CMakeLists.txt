find_package(GTest REQUIRED)
include(GoogleTest)

# Shared main: GoogleTest plus a listener that fails any test during which MuJoCo warned.
add_library(sylva_test_main STATIC test_main.cpp)
target_link_libraries(sylva_test_main PUBLIC GTest::gtest sylva::world)
sylva_target_options(sylva_test_main)
target_compile_definitions(sylva_test_main PUBLIC SYLVA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# sylva_test_folder(sim/sensors LIBS sylva::sensors): one test executable per tests/sim/sensors/*_test.cpp,
# named after its path (sim_sensors_lidar_test).
function(sylva_test_folder dir)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp")
  string(REPLACE "/" "_" prefix "${dir}")
  foreach(src ${sources})
    get_filename_component(name ${src} NAME_WE)
    sylva_test(${prefix}_${name} SOURCES ${src} LIBS ${ARG_LIBS})
  endforeach()
endfunction()

# The layout: docs/design.md's table against the targets and the includes.
sylva_test(design_test SOURCES design_test.cpp)
target_compile_definitions(design_test PRIVATE SYLVA_BUILD_DIR="${CMAKE_BINARY_DIR}")

# system/ (some tests use the simulator to make realistic input: tests are outside the firewall)
sylva_test_folder(system LIBS sylva::system)
sylva_test_folder(system/msgs LIBS sylva::msgs)
sylva_test_folder(system/lio LIBS sylva::system sylva::sim)
sylva_test_folder(system/graph LIBS sylva::system sylva::sim Ceres::ceres)

sylva_test_folder(random LIBS sylva::random)
sylva_test_folder(scenes LIBS sylva::scenes)

# sim/
sylva_test_folder(sim/world LIBS sylva::world)
sylva_test_folder(sim/flight LIBS sylva::flight)
sylva_test_folder(sim/sensors LIBS sylva::sensors)
sylva_test_folder(sim/perturb LIBS sylva::perturb)
sylva_test_folder(sim/payload LIBS sylva::payload)

# eval/
sylva_test_folder(eval/config LIBS sylva::config)
sylva_test_folder(eval/metrics LIBS sylva::metrics sylva::random)
sylva_test_folder(eval/scenario LIBS sylva::scenario)
sylva_test_folder(eval/drive LIBS sylva::drive)
sylva_test_folder(eval/study LIBS sylva::study)
sylva_test_folder(eval/report LIBS sylva::report sylva::study sylva::drive)
sylva_test_folder(eval/cli LIBS sylva::cli)
target_link_libraries(eval_study_results_db_test PRIVATE SQLite::SQLite3)
# These start real `sylva` processes.
foreach(t eval_cli_main_test eval_study_sweep_runner_test eval_study_slurm_test eval_study_run_process_test)
  target_compile_definitions(${t} PRIVATE SYLVA_CLI="$<TARGET_FILE:sylva>")
  add_dependencies(${t} sylva)
endforeach()
