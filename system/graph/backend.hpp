#pragma once
// The back end (LIO-SAM's factor graph, on Ceres): one state per keyframe (pose, velocity, IMU
// biases) tied by IMU preintegration factors (T-Eq. 4.17-4.20), LiDAR odometry factors (the front
// end's T_i^-1 T_j, T-Eq. 4.28), GPS position factors and loop-closure factors.
//
// - Sliding-window smoother: after each keyframe the last `window_keyframes` states are
//   optimised with every factor that touches them, older states held fixed (they condition the
//   window instead of being marginalised).
// - Global pose graph: after a loop closure, the first GPS alignment, and every
//   `gps.global_every` GPS factors, every state is optimised together.
// - GPS (T-Eq. / SPEC: "only when the estimated position covariance exceeds the GPS covariance"):
//   fixes are converted to local east-north-up (GeographicLib), interpolated linearly to the
//   keyframe's stamp, and added as a factor when the keyframe's position variance, propagated
//   along the odometry chain since the last GPS factor, exceeds the fix's. The stack's world
//   frame has an arbitrary yaw, so the world -> ENU alignment (yaw and translation) is estimated
//   too, first in closed form once the fixes span `gps.align_spread_m`.
// - Loop closure: the nearest older keyframe within `loop_closure.search_radius_m` (and at least
//   `loop_closure.min_age_s` older), the new keyframe's features registered against the features of
//   the candidate's neighbouring keyframes [c - u, c + u] (the scan matcher, point-to-line and
//   point-to-plane), accepted when the mean squared distance of its planar points to the submap
//   (PCL's fitness score) is under `loop_closure.fitness_m2`.
// Robust kernels (Huber / Cauchy) are configurable per factor kind. No non-finite estimate ever
// leaves: a failed or non-finite solve restores the previous estimates and is counted.

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "system/graph/backend_config.hpp"
#include "system/lio/odometry.hpp"
#include "system/msgs/messages.hpp"

namespace sylva::graph {

struct KeyframeInput {
  msgs::TimeNs stamp_ns = 0;
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();  // the front end's
  // The front end's pose of the previous keyframe as it holds it now: the odometry factor is
  // T_previous^-1 T_world_body. A front end that follows the back end's corrections holds the
  // corrected pose there, not the one it reported then; without it the reported one is used.
  bool has_previous = false;
  Eigen::Isometry3d T_previous = Eigen::Isometry3d::Identity();
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();
  bool degenerate = false;
  // The registration's Gauss-Newton Hessian (lio::MatchResult::hessian); zero: none.
  Eigen::Matrix<double, 6, 6> registration_hessian = Eigen::Matrix<double, 6, 6>::Zero();
  std::shared_ptr<const lio::KeyframeFeatures> features;
};

struct BackendStats {
  int keyframes = 0, imu_factors = 0, odometry_factors = 0, gps_factors = 0, loop_closures = 0;
  int loop_attempts = 0, loop_rejected = 0;
  int window_solves = 0, global_solves = 0, failed_solves = 0;
  int gnss_fixes = 0, gnss_rejected = 0, imu_rejected = 0;
  bool gps_aligned = false;
};

struct KeyframeUpdate {
  bool changed = false;  // the estimates moved (the front end should follow)
  bool loop_closed = false;
  bool global = false;  // a global optimisation ran
  double loop_ms = 0;   // the loop-closure attempt's share of the time
};

class Backend {
 public:
  Backend(const Eigen::Isometry3d& T_body_lidar, const BackendConfig& config = {});
  ~Backend();
  Backend(const Backend&) = delete;
  Backend& operator=(const Backend&) = delete;

  void AddImu(const msgs::ImuSample& sample);  // time order, the keyframes' clock
  void AddGnss(const msgs::GnssFix& fix);      // time order
  // A new keyframe (after its IMU): adds its factors, optimises, looks for a loop.
  KeyframeUpdate AddKeyframe(const KeyframeInput& keyframe);

  // Current estimates, one per keyframe in order.
  std::vector<Eigen::Isometry3d> Poses() const;
  std::vector<msgs::TimeNs> Stamps() const;
  Eigen::Vector3d LastVelocity() const;
  Eigen::Vector3d LastBiasGyro() const;
  Eigen::Vector3d LastBiasAccel() const;
  // The world -> ENU alignment (yaw rad, translation m) once known.
  bool GpsAlignment(double* yaw, Eigen::Vector3d* t) const;
  const BackendStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sylva::graph
