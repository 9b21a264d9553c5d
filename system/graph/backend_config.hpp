#pragma once
// The back end's settings (system.back_end and the factors' sections beside it: odometry_factors,
// imu_factors, gps, loop_closure), each field named as its YAML key and checked by its struct's
// Validate().

#include <Eigen/Core>
#include <string>

#include "system/lio/imu_preintegration.hpp"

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

}  // namespace sylva::graph
