#pragma once
// Flight plans: lawn-mower survey over the canopy, a closed loop under the canopy routed through
// gaps between stems, and explicit waypoints. A plan becomes a Path, then a ReferenceTrajectory;
// `CheckPlan` refuses a reference that would bring the UAV too close to anything.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "sim/flight/loop_router.hpp"
#include "sim/flight/reference_trajectory.hpp"
#include "sim/world/world.hpp"

namespace sylva::sim {

struct LawnmowerConfig {
  double altitude_m = 30;  // above ground (thesis, ch. 6)
  double speed_mps = 3;
  double line_spacing_m = 20;
  double margin_m = 10;                    // from the forest edge, when `area` is unset
  double heading_deg = 0;                  // direction of the survey lines from +x
  std::array<double, 4> area{0, 0, 0, 0};  // x_min y_min x_max y_max (m); all 0: forest - margin
};

struct WaypointsConfig {
  double speed_mps = 2;
  std::vector<Eigen::Vector3d> points;  // x y (m) and z
  bool z_above_ground = true;           // z is height above the terrain (else absolute)
  bool closed = false;                  // return to the first point
};

struct FlightPlanConfig {
  std::string plan = "lawnmower";  // lawnmower | loop | waypoints
  LawnmowerConfig lawnmower;
  LoopConfig loop;
  WaypointsConfig waypoints;
  double max_accel_mps2 = 1.0;
  double max_lateral_accel_mps2 = 1.0;
  double corner_radius_m = 4;
  double hover_s = 2;
  double clearance_m = 0.5;  // required free space beyond the UAV radius (m)
};

struct PlanConflict {
  bool found = false;
  double t_s = 0;
  Eigen::Vector3d where = Eigen::Vector3d::Zero();  // reference position at the conflict
  std::uint32_t object_id = 0;                      // 0 = terrain
  double distance_m = 0;                            // to the nearest surface (< 0: below ground)
  bool outside = false;                             // leaves the forest's area
  std::string Describe(const World& world, double required_m) const;
};

// The reference for a plan in a world; throws PlanError when it cannot be built or when
// `CheckPlan` finds a conflict.
ReferenceTrajectory PlanFlight(const World& world, const FlightPlanConfig& config);

// The first point of the reference closer than `required_m` to any surface or outside the forest.
PlanConflict CheckPlan(const World& world, const ReferenceTrajectory& ref, double required_m);

// The individual paths (exposed for tests).
Path LawnmowerPath(const World& world, const LawnmowerConfig& config);
Path WaypointPath(const World& world, const WaypointsConfig& config);
Path LoopPath(const World& world, const LoopConfig& config, double required_clearance_m);

std::string ValidatePlan(const FlightPlanConfig& config);  // empty when valid

}  // namespace sylva::sim
