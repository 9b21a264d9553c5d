#pragma once
// Routes a closed loop under the canopy: a clearance map at flight height (distance to the
// nearest surface, from Embree point queries), then the cheapest walk on that grid that winds
// once around the loop's centre (preferring open space and the asked radius), then
// line-of-sight shortcuts.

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
