sylva_library(eval
  SOURCES yaml_config.cpp scenario.cpp progress.cpp tum.cpp trajectory_metrics.cpp dataset.cpp payload.cpp slam_run.cpp run.cpp export.cpp sweep.cpp results_db.cpp curves.cpp sweep_runner.cpp gate.cpp report.cpp cli/commands.cpp
  LIBS sylva::sim sylva::scenes sylva::system yaml-cpp Threads::Threads
  PRIVATE_LIBS fmt::fmt nlohmann_json::nlohmann_json PNG::PNG SQLite::SQLite3)

add_executable(sylva cli/main.cpp)
target_link_libraries(sylva PRIVATE sylva::eval CLI11::CLI11)
sylva_target_options(sylva)
# The report script (eval/report/sylva_report.py) is found in the source tree.
target_compile_definitions(sylva_eval PRIVATE SYLVA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
