#pragma once
// What `sylva run` and `sylva export` share before any sensor: the scenario's forest, the world
// built from it, the flight plan and the flight, with each stage's wall time.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "eval/metrics/tum.hpp"
#include "eval/scenario/scenario.hpp"
#include "scenes/forest.hpp"
#include "sim/flight/flight.hpp"
#include "sim/flight/flight_plan.hpp"
#include "sim/world/world.hpp"

namespace sylva::eval {

// Builds the scenario's forest (generated from its stand, or loaded from its scene file).
scenes::Forest MakeForest(const Scenario& scenario);

// The world and flight settings a scenario implies.
sim::WorldConfig WorldConfigFor(const Scenario& scenario, bool render_model);
sim::FlightConfig FlightConfigFor(const Scenario& scenario);
// Physics steps between gt.tum lines (the truth is 1 kHz; output.gt_rate_hz divides it).
int GtStride(const Scenario& scenario);

// Every `stride`-th state of a trajectory (stride >= 1), the last state always included, as TUM
// poses of the body frame.
std::vector<TumPose> TruthPoses(const sim::Trajectory& truth, int stride);

struct FlownScenario {
  std::unique_ptr<const sim::World> world;  // owns the forest
  sim::ReferenceTrajectory reference;
  sim::FlightResult flight;
  std::map<std::string, double> stage_seconds;  // "scene", "world", "plan", "flight"
};

// Forest -> world -> plan -> flight. `after_stage` (optional) is told each stage's name and
// seconds once it is done, with the forest (the world's, after the "world" stage); `progress`
// (optional) the flight's fraction done. Throws SceneFileError / PlanError for bad input.
struct FlightStages {
  std::function<void(const std::string& stage, double seconds, const scenes::Forest& forest,
                     const FlownScenario& so_far)>
      after_stage;
  std::function<void(double fraction)> progress;
};
FlownScenario FlyScenario(const Scenario& scenario, bool render_model,
                          const FlightStages& stages = {});

}  // namespace sylva::eval
