# Studies: sweep files, the sweep runner (processes, resume, Slurm), the results database, robustness
# curves and their summaries, gates.
sylva_library(study
  SOURCES sweep.cpp results_db.cpp curves.cpp run_process.cpp sweep_runner.cpp slurm.cpp gate.cpp
  LIBS sylva::scenario sylva::config Threads::Threads
  PRIVATE_LIBS fmt::fmt nlohmann_json::nlohmann_json SQLite::SQLite3)
