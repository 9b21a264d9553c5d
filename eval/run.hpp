#pragma once
// The run driver: scenario -> forest -> world -> flight plan -> flight, and the run folder:
//   scenario.yaml  the fully resolved scenario
//   gt.tum         ground-truth body trajectory (TUM format) at output.gt_rate_hz
//   topdown.png    the forest with the flown path
//   run.log        what ran, with timings;  run.json  the same as data
//   est_scans.tum, est_keyframes.tum, timing.csv, metrics.json   the stack's estimates and their
//                  score (system.enabled; see eval/slam_run.hpp)

#include <cstdio>
#include <map>
#include <string>

#include "eval/scenario.hpp"
#include "eval/slam_run.hpp"
#include "scenes/forest.hpp"
#include "sim/flight.hpp"

namespace sylva::eval {

struct RunSummary {
  std::map<std::string, double> stage_seconds;  // "scene", "world", "plan", "flight", "write"
  sim::FlightStats flight;
  double plan_length_m = 0, plan_duration_s = 0;
  std::size_t trees = 0, objects = 0, parts = 0;
  bool stack_ran = false;
  SlamSummary slam;
};

// Builds the scenario's forest (generated from its stand, or loaded from its scene file).
scenes::Forest MakeForest(const Scenario& scenario);

// The world and flight settings a scenario implies (shared by `sylva run` and `sylva export`).
sim::WorldConfig WorldConfigFor(const Scenario& scenario, bool render_model);
sim::FlightConfig FlightConfigFor(const Scenario& scenario);
// Physics steps between gt.tum lines (the truth is 1 kHz; output.gt_rate_hz divides it).
int GtStride(const Scenario& scenario);

// Runs everything and writes the run folder (created if needed). Progress and stage lines go to
// `log_out` (may be null). Throws ConfigError / SceneFileError / PlanError for bad input; files
// written before a failure stay (scenario.yaml is written first).
RunSummary RunScenario(const Scenario& scenario, const std::string& out_dir, std::FILE* log_out);

}  // namespace sylva::eval
