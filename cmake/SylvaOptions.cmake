# Compiler settings for Sylva's own targets only (never directory-scoped).
function(sylva_target_options target)
  target_compile_features(${target} PUBLIC cxx_std_17)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()

# sylva_library(NAME SOURCES a.cpp b.cpp LIBS dep1 dep2 [PRIVATE_LIBS ...])
# Creates the static library sylva_NAME with the alias sylva::NAME; headers are included as
# "NAME/file.hpp" from the repository root.
function(sylva_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;PRIVATE_LIBS" ${ARGN})
  add_library(sylva_${name} STATIC ${ARG_SOURCES})
  add_library(sylva::${name} ALIAS sylva_${name})
  target_include_directories(sylva_${name} PUBLIC "${PROJECT_SOURCE_DIR}")
  target_link_libraries(sylva_${name} PUBLIC ${ARG_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
  sylva_target_options(sylva_${name})
endfunction()

# sylva_test(lidar_test SOURCES sim/lidar_test.cpp LIBS sylva::sim)
# One GoogleTest executable per source file, registered with CTest.
function(sylva_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} sylva_test_main)
  sylva_target_options(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
                       PROPERTIES TIMEOUT ${ARG_TIMEOUT} DISCOVERY_TIMEOUT 60)
endfunction()
