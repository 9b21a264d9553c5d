#pragma once
// The whole LiDAR-inertial stack as LIO-SAM arranges it: the front end (system/lio) registers
// every scan and picks keyframes; each keyframe goes to the back end (the factor graph), whose
// estimates the front end then follows: its local map is rebuilt from the optimised keyframes,
// its current pose moves with the last one, and its velocity and IMU biases come from the
// smoother. Inputs are messages only; the outputs are the per-scan front-end poses and the
// optimised keyframes.

#include <memory>
#include <vector>

#include "system/graph/backend.hpp"
#include "system/lio/odometry.hpp"

namespace sylva::graph {

struct StackConfig {
  // The front end predicts with the accelerometer here, since the back end estimates its bias
  // (turned off when the back end or its IMU factors are).
  lio::OdometryConfig front_end = [] {
    lio::OdometryConfig c;
    c.use_accelerometer = true;
    return c;
  }();
  BackendConfig back_end;
  // "key: rule" for the first bad setting, the key as the YAML names it under `system`
  // ("front_end.keyframe_m", "loop_closure.sigma_m"); empty when valid.
  std::string Validate() const;
};

struct StackScan {
  lio::ScanEstimate front;  // the front end's estimate of this scan (before the back end ran)
  KeyframeUpdate back;      // what the back end did (keyframes only)
  double back_end_ms = 0;   // back end and front-end correction
  double total_ms = 0;      // front end + back end
};

class LioSam {
 public:
  LioSam(const Eigen::Isometry3d& T_body_lidar, const StackConfig& config = {});
  void AddImu(const msgs::ImuSample& sample);
  void AddGnss(const msgs::GnssFix& fix);
  StackScan AddScan(const msgs::LidarScan& scan);

  // The keyframes: the back end's optimised estimates, or the front end's with it disabled.
  std::vector<std::pair<msgs::TimeNs, Eigen::Isometry3d>> Keyframes() const;
  const BackendStats& back_end_stats() const { return back_.stats(); }
  const lio::LidarInertialOdometry& front_end() const { return front_; }
  const StackConfig& config() const { return config_; }

 private:
  StackConfig config_;
  lio::LidarInertialOdometry front_;
  Backend back_;
};

}  // namespace sylva::graph
