# The `sylva` program: its commands (a library, for the tests) and main.
sylva_library(cli
  SOURCES commands.cpp
  LIBS sylva::drive sylva::study sylva::report sylva::metrics sylva::scenario sylva::config
  PRIVATE_LIBS fmt::fmt)

add_executable(sylva main.cpp)
target_link_libraries(sylva PRIVATE sylva::cli CLI11::CLI11)
sylva_target_options(sylva)
