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

#include "system/lio/imu_preintegration.hpp"
#include "system/lio/odometry.hpp"
#include "system/msgs/messages.hpp"

namespace sylva::graph {

enum class Kernel { kNone, kHuber, kCauchy };
// "none", "huber", "cauchy"; false for another name.
bool ParseKernel(const std::string& name, Kernel* kind);
const char* KernelName(Kernel kind);

struct OdometryFactorConfig {
  double sigma_rad = 2e-3, sigma_m = 2e-2;  // per keyframe step
  double degenerate_scale = 10;  // sigmas times this where the registration was degenerate
  // Weight each step by its registration's information (the matcher's Hessian over residuals of
  // this sigma) on top of the sigmas above as a floor, where the front end passes the Hessian;
  // degenerate_scale then does not apply. Off by default: over the canopy it changed ATE little
  // (0.255 -> 0.240 m, seed 1), and on a bare clearing it hands the weak horizontal directions to
  // the IMU, which drifts there (6.6 m against 1.2 m).
  bool from_registration = false;
  double residual_sigma_m = 0.1;
  Kernel kernel = Kernel::kNone;
  double kernel_scale = 1.0;  // on the whitened residual (in standard deviations)
  std::string Validate() const;
};

struct ImuFactorConfig {
  bool enabled = true;
  lio::ImuNoise noise;
  double prior_sigma_v = 0.5;    // first keyframe's velocity (m/s)
  double prior_sigma_bg = 5e-3;  // turn-on bias priors (rad/s, m/s^2)
  double prior_sigma_ba = 0.1;
  // Floors on each factor's increment sigmas (rad, m/s, m; ImuFactor's). Over the canopy the
  // LiDAR's rotation is the better one, and the over-canopy scenario sets a 2 mrad floor: it
  // stops the gyro's turn (its scale factor and misalignment err with one sign through a turn)
  // from yawing the map against the track (ATE 0.08-0.09 m against 0.09-0.24 m on seeds 1-3).
  // Under the canopy the tighter default does better.
  double min_sigma_rad = 5e-4, min_sigma_v = 1e-2, min_sigma_m = 1e-2;
  std::string Validate() const;
};

struct GpsConfig {
  bool enabled = true;
  bool always = false;         // true: a factor at every keyframe with a fix, no covariance gate
  double max_sigma_m = 5;      // fixes with a larger horizontal GST sigma are not used
  double min_sigma_m = 0.5;    // floor on the fix's sigma
  double max_gap_s = 0.5;      // fixes bracketing a keyframe no farther apart than this
  double align_spread_m = 20;  // fixes spanning this far (horizontally) fix the alignment's yaw
  int global_every = 3;        // global optimisation after this many new GPS factors
  Eigen::Vector3d antenna_in_body = Eigen::Vector3d(0, 0, 0.25);
  Kernel kernel = Kernel::kHuber;
  double kernel_scale = 2.0;
  std::string Validate() const;
};

struct LoopClosureConfig {
  bool enabled = true;
  double search_radius_m = 15;  // LIO-SAM's history keyframe search radius
  double min_age_s = 30;        // and time difference
  int neighbours = 12;          // submap: keyframes [c - u, c + u] of the candidate
  double fitness_m2 = 0.3;      // accept below this mean squared distance (LIO-SAM's 0.3)
  double interval_s = 1.0;      // at most one attempt per interval
  double max_correction_m = 5;  // a registration that moves the keyframe farther is refused
  double sigma_m = 0.05, sigma_rad = 0.005;  // the loop factor's
  // Huber: a true loop starts many sigmas off (the drift it corrects); Cauchy would mute it.
  Kernel kernel = Kernel::kHuber;
  double kernel_scale = 3.0;
  std::string Validate() const;
};

struct BackendConfig {
  bool enabled = true;  // false: the front end's keyframes are the output
  int window_keyframes = 10;
  int window_iterations = 6, global_iterations = 20;
  // The factors' settings, each its own YAML section beside back_end (system.odometry_factors,
  // system.imu_factors, system.gps, system.loop_closure).
  OdometryFactorConfig odometry_factors;
  ImuFactorConfig imu_factors;
  GpsConfig gps;
  LoopClosureConfig loop_closure;
  // "key: rule" for the first bad setting, the key as the YAML names it from system
  // ("back_end.window_keyframes", "loop_closure.sigma_m"); empty when valid.
  std::string Validate() const;
};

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
