#pragma once
// A flyable reference: a 3D path turned into position, velocity, acceleration and yaw as smooth
// functions of time, with speed limited by curvature (lateral acceleration) and by the
// acceleration limit, starting and ending in a hover.

#include <Eigen/Geometry>
#include <vector>

namespace sylva::sim {

struct Path {
  std::vector<Eigen::Vector3d> points;  // world frame (m)
  bool closed = false;                  // a loop: the flight returns to points.front()
};

struct ProfileConfig {
  double speed_mps = 3;         // cruise speed
  double max_accel_mps2 = 1.0;  // along-track acceleration limit
  double max_lateral_accel_mps2 = 1.0;
  double corner_radius_m = 4;  // path smoothing scale at corners
  double hover_s = 2;          // hover before and after
};

struct ReferenceSample {
  double t_s = 0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero(),
                  a = Eigen::Vector3d::Zero();
  double yaw = 0, yaw_rate = 0;  // heading from +x, counter-clockwise (rad, rad/s)
};

class ReferenceTrajectory {
 public:
  static constexpr double kDt = 0.01;  // sample spacing (s)

  ReferenceTrajectory() = default;
  // Throws std::invalid_argument for a path with fewer than two distinct points.
  ReferenceTrajectory(const Path& path, const ProfileConfig& config);

  ReferenceSample Sample(double t_s) const;  // linear interpolation; clamped to [0, duration]
  double duration_s() const { return samples_.empty() ? 0.0 : samples_.back().t_s; }
  double length_m() const { return length_m_; }
  const std::vector<ReferenceSample>& samples() const { return samples_; }

 private:
  std::vector<ReferenceSample> samples_;
  double length_m_ = 0;
};

}  // namespace sylva::sim
