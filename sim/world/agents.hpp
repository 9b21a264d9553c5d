#pragma once
// Dynamic agents: people or animals walking through the forest during a window, as upright
// capsules on the terrain moving in straight lines and turning back at the forest's edge. The
// static Embree scene does not hold them: sensors intersect them analytically at each firing's
// time. Labelled class `other`, instance ids from kAgentIdBase (each set its own run of them).

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "scenes/forest.hpp"
#include "system/msgs/time.hpp"

namespace sylva::sim {

constexpr std::uint32_t kAgentIdBase = 0xF0000000u;

struct AgentHit {
  double distance = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // facing the ray
  std::uint32_t id = 0;
};

class AgentSet {
 public:
  // `count` agents of `radius_m` and `height_m` walking at `speed_mps`, present in [start, end),
  // with instance ids first_id, first_id + 1, ...
  AgentSet(const scenes::Forest& forest, int count, double speed_mps, double start_s, double end_s,
           std::uint64_t seed, double radius_m = 0.25, double height_m = 1.7,
           std::uint32_t first_id = kAgentIdBase);

  // Ground position of agent k at true time t (metres, world frame).
  Eigen::Vector3d Position(int k, msgs::TimeNs t_ns) const;
  bool Present(msgs::TimeNs t_ns) const;
  // The nearest agent hit along a unit ray within t_max, at time t.
  std::optional<AgentHit> Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                    double t_max, msgs::TimeNs t_ns) const;
  int size() const { return static_cast<int>(start_.size()); }
  std::uint32_t id(int k) const { return first_id_ + static_cast<std::uint32_t>(k); }  // of agent k
  double reflectivity() const { return 0.5; }  // clothing / fur at 903 nm
  // Clothing / fur as the cameras see it: diffuse albedo (linear RGB) and NIR reflectance.
  static constexpr float kRgb[3] = {0.45f, 0.32f, 0.25f};
  static constexpr double kNir = 0.45;
  double radius() const { return radius_; }
  double height() const { return height_; }

 private:
  const scenes::Terrain& terrain_;
  double half_x_, half_y_, speed_, start_s_, end_s_, radius_, height_;
  std::uint32_t first_id_;
  std::vector<Eigen::Vector2d> start_, heading_;
};

}  // namespace sylva::sim
