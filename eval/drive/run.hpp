#pragma once
// The run driver: scenario -> forest -> world -> flight plan -> flight (eval/drive/fly.hpp) -> the
// stack, and the run folder:
//   scenario.yaml  the fully resolved scenario
//   gt.tum         ground-truth body trajectory (TUM format) at output.gt_rate_hz
//   topdown.png    the forest with the flown path
//   run.log        what ran, with timings;  run.json  the same as data
//   est_scans.tum, est_keyframes.tum, timing.csv, metrics.json   the stack's estimates and their
//                  score (system.enabled; see eval/drive/slam_run.hpp)

#include <cstdio>
#include <map>
#include <string>

#include "eval/drive/fly.hpp"
#include "eval/drive/slam_run.hpp"
#include "eval/scenario/scenario.hpp"
#include "scenes/forest.hpp"
#include "sim/flight/flight.hpp"

namespace sylva::eval {

struct RunSummary {
  std::map<std::string, double> stage_seconds;  // "scene", "world", "plan", "flight", "write"
  sim::FlightStats flight;
  double plan_length_m = 0, plan_duration_s = 0;
  std::size_t trees = 0, objects = 0, parts = 0;
  bool stack_ran = false;
  SlamSummary slam;
};

// Runs everything and writes the run folder (created if needed). Progress and stage lines go to
// `log_out` (may be null). Throws ConfigError / SceneFileError / PlanError for bad input; files
// written before a failure stay (scenario.yaml is written first).
RunSummary RunScenario(const Scenario& scenario, const std::string& out_dir, std::FILE* log_out);

}  // namespace sylva::eval
