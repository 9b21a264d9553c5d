#pragma once
// Routes a closed loop under the canopy: a clearance map at flight height (distance to the
// nearest surface, from Embree point queries), waypoints on a circle snapped to free space, A*
// between them preferring open ground, and line-of-sight shortcuts.

#include <Eigen/Core>
#include <vector>

namespace sylva::sim {

class World;
struct LoopConfig;

// A closed polygon (first point not repeated) whose every point and edge is at least
// `required_clearance_m` from any surface at the loop's height. Throws PlanError when no loop
// exists, naming where it got stuck.
std::vector<Eigen::Vector2d> RouteLoop(const World& world, const LoopConfig& config, double required_clearance_m);

}  // namespace sylva::sim
