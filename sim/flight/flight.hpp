#pragma once
// Flies the UAV body along a reference in MuJoCo (1 kHz), recording ground truth at every step.
// The physics model holds the UAV alone; proximity to the forest is monitored through Embree
// every `monitor_every` steps, so a step costs the same in any forest.

#include <functional>
#include <string>

#include "sim/flight/controller.hpp"
#include "sim/flight/ground_truth.hpp"
#include "sim/flight/reference_trajectory.hpp"
#include "sim/world/world.hpp"

namespace sylva::sim {

struct FlightConfig {
  ControllerGains gains;
  double max_duration_s = 0;         // 0: fly the whole reference
  int monitor_every = 10;            // steps between proximity checks
  double max_tracking_error_m = 10;  // beyond this (or below the terrain) the flight has diverged
};

struct FlightStats {
  long steps = 0;
  double sim_seconds = 0, wall_seconds = 0;
  double realtime_factor = 0;                     // simulated seconds per wall second
  double tracking_rms_m = 0, tracking_max_m = 0;  // |p - p_ref|
  long tilt_limited_steps = 0, thrust_limited_steps = 0;
  long proximity_violations = 0;  // monitor samples closer than the UAV radius to a surface
  std::string first_violation;    // where, for the report
  long non_finite_states = 0;     // NaN/Inf in the physics (the flight stops there)
  bool diverged = false;          // lost control: stopped at `divergence`
  std::string divergence;         // where and why
};

struct FlightResult {
  Trajectory airframe;  // the UAV's rigid body, one state per physics step (1 kHz)
  Trajectory truth;     // the body (= IMU) frame: the payload, mounted on the
                        // airframe at PayloadMount(world.config().payload_pitch_deg)
  FlightStats stats;
};

// `progress` (optional) is called about 100 times with the fraction done.
FlightResult Fly(const World& world, const ReferenceTrajectory& reference,
                 const FlightConfig& config, const std::function<void(double)>& progress = {});

}  // namespace sylva::sim
