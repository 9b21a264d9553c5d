#pragma once
// Routes a closed loop under the canopy: a clearance map at flight height (distance to the
// nearest surface, from Embree point queries), then the cheapest walk on that grid that winds
// once around the loop's centre (preferring open space and the asked radius), then
// line-of-sight shortcuts.

#include <Eigen/Core>
#include <stdexcept>
#include <vector>

namespace sylva::sim {

class World;

// Thrown when a plan cannot be made or would hit something; the message says where.
class PlanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LoopConfig {
  double height_m = 4;  // above ground (thesis: ~10 m under a tall eucalyptus canopy;
                        // our stands carry crowns from ~4 m, so 4 m is under them)
  double speed_mps = 1;
  double length_m = 50;  // approximate loop length (thesis: ~50 m)
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  int waypoints = 8;     // the routed loop is simplified into legs of at most length/waypoints
  double grid_m = 0.25;  // routing grid resolution (m)
};

// A closed polygon (first point not repeated) whose every point and edge is at least
// `required_clearance_m` from any surface at the loop's height. Throws PlanError when no loop
// exists, naming where it got stuck.
std::vector<Eigen::Vector2d> RouteLoop(const World& world, const LoopConfig& config,
                                       double required_clearance_m);

}  // namespace sylva::sim
