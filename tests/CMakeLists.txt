find_package(GTest REQUIRED)
include(GoogleTest)

# Shared main: GoogleTest plus a listener that fails any test during which MuJoCo warned.
add_library(sylva_test_main STATIC test_main.cpp)
target_link_libraries(sylva_test_main PUBLIC GTest::gtest sylva::sim)
sylva_target_options(sylva_test_main)
target_compile_definitions(sylva_test_main PUBLIC SYLVA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# system/
sylva_test(firewall_test SOURCES system/firewall_test.cpp LIBS sylva::system)
sylva_test(time_test SOURCES system/msgs/time_test.cpp LIBS sylva::system)
file(GLOB LIO_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/system/lio/*_test.cpp")
foreach(src ${LIO_TESTS})
  get_filename_component(name ${src} NAME_WE)
  # Some use the simulator to make realistic input (tests are outside the firewall).
  sylva_test(lio_${name} SOURCES ${src} LIBS sylva::system sylva::sim)
endforeach()
file(GLOB GRAPH_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/system/graph/*_test.cpp")
foreach(src ${GRAPH_TESTS})
  get_filename_component(name ${src} NAME_WE)
  sylva_test(graph_${name} SOURCES ${src} LIBS sylva::system sylva::sim Ceres::ceres)
endforeach()

# scenes/
file(GLOB SCENES_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/scenes/*_test.cpp")
foreach(src ${SCENES_TESTS})
  get_filename_component(name ${src} NAME_WE)
  sylva_test(scenes_${name} SOURCES ${src} LIBS sylva::scenes)
endforeach()

# sim/
file(GLOB SIM_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/sim/*_test.cpp")
foreach(src ${SIM_TESTS})
  get_filename_component(name ${src} NAME_WE)
  sylva_test(sim_${name} SOURCES ${src} LIBS sylva::sim)
endforeach()

# eval/
file(GLOB EVAL_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/eval/*_test.cpp")
foreach(src ${EVAL_TESTS})
  get_filename_component(name ${src} NAME_WE)
  sylva_test(eval_${name} SOURCES ${src} LIBS sylva::eval)
endforeach()
sylva_test(eval_cli_commands_test SOURCES eval/cli/commands_test.cpp LIBS sylva::eval)
sylva_test(eval_cli_main_test SOURCES eval/cli/main_test.cpp LIBS sylva::eval)
target_compile_definitions(eval_cli_main_test PRIVATE SYLVA_CLI="$<TARGET_FILE:sylva>")
add_dependencies(eval_cli_main_test sylva)
target_link_libraries(eval_results_db_test PRIVATE SQLite::SQLite3)
# The runner starts real `sylva run` processes.
target_compile_definitions(eval_sweep_runner_test PRIVATE SYLVA_CLI="$<TARGET_FILE:sylva>")
add_dependencies(eval_sweep_runner_test sylva)
