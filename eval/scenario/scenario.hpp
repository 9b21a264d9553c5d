#pragma once
// A scenario: which forest, which flight, which airframe and payload, which seed. Loaded from
// YAML with strict validation (file, line and key in every error) and `--set` overrides;
// written back fully resolved.

#include <cstdint>
#include <string>
#include <vector>

#include "scenes/stand.hpp"
#include "sim/flight/controller.hpp"
#include "sim/flight/flight_plan.hpp"
#include "sim/payload/sensors_config.hpp"
#include "sim/perturb/perturbation.hpp"
#include "sim/world/uav.hpp"
#include "system/graph/lio_sam.hpp"

namespace sylva::eval {

struct SceneSource {
  std::string stand = "mixed_broadleaf";   // a built-in stand type (ignored with `file`)
  std::array<double, 2> size_m{100, 100};  // the default 1 ha forest
  std::string file;                        // a scene.json to load instead of generating
  scenes::StandConfig params = scenes::StandPreset("mixed_broadleaf");  // stand overrides
};

struct PayloadConfig {
  double mount_pitch_deg =
      30;  // docs/sensors.md: payload pitched 30 degrees (brackets in 15 deg steps)
};

// The system under test, as `sylva run` drives it.
struct SystemConfig {
  bool enabled = true;  // false: simulate and write the truth only
  graph::StackConfig
      stack;  // keys: system.front_end, back_end, odometry_factors, imu_factors, gps, loop_closure
};

struct OutputConfig {
  double gt_rate_hz = 100;  // rate of gt.tum (the simulation keeps 1 kHz internally)
};

struct Scenario {
  std::string name = "default";
  std::uint64_t seed = 1;
  double duration_s = 0;  // 0: the whole flight plan
  SceneSource scene;
  sim::FlightPlanConfig flight;
  sim::ControllerGains controller;
  sim::UavConfig uav;
  PayloadConfig payload;
  sim::SensorsConfig sensors;              // YAML key `sim`
  std::vector<sim::Perturbation> perturb;  // applied in order, each in its window
  SystemConfig system;
  OutputConfig output;
};

// The built-in default: the default 1 ha mixed_broadleaf forest with understory, flown by an
// over-canopy lawn-mower, with `overrides` ("key.path=value") applied.
Scenario DefaultScenario(const std::vector<std::string>& overrides = {});

// Reads and validates a scenario file; throws ConfigError naming file, line and key.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});

// Parses YAML text (`source_name` is used in messages; `default_name` names a scenario that
// has no `name` key, after overrides).
Scenario ParseScenario(const std::string& yaml_text, const std::string& source_name,
                       const std::vector<std::string>& overrides = {},
                       const std::string& default_name = "");

// The fully resolved scenario as YAML (every key, defaults included); parsing it gives the same.
std::string ScenarioToYaml(const Scenario& scenario);

}  // namespace sylva::eval
