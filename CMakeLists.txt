cmake_minimum_required(VERSION 3.22)
project(sylva VERSION 0.1.0 LANGUAGES C CXX)

# Release unless the user asked for something else (never forced).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

option(SYLVA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SYLVA_BUILD_BENCH "Build the benchmarks under bench/" ON)

include(cmake/SylvaOptions.cmake)
include(cmake/SylvaDependencies.cmake)

# One static library per top folder; the data flow is system <- (nothing of ours),
# scenes -> sim -> eval, hil -> system msgs.
add_subdirectory(system)
add_subdirectory(scenes)
add_subdirectory(sim)
add_subdirectory(hil)
add_subdirectory(eval)

if(SYLVA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SYLVA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
