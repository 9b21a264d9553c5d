# Trajectory metrics as evo defines them, and TUM files. Knows nothing of the simulator.
sylva_library(metrics
  SOURCES tum.cpp trajectory_metrics.cpp
  LIBS sylva::config Eigen3::Eigen
  PRIVATE_LIBS fmt::fmt nlohmann_json::nlohmann_json)
