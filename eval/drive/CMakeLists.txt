# Driving runs: the flown scenario, the payload's streams, the stack's run on them, dataset export
# and reading, progress.
sylva_library(drive
  SOURCES progress.cpp fly.cpp dataset.cpp slam_run.cpp run.cpp export.cpp
  LIBS sylva::scenario sylva::metrics sylva::sim sylva::scenes sylva::system Threads::Threads
  PRIVATE_LIBS fmt::fmt nlohmann_json::nlohmann_json PNG::PNG)
