#pragma once
// The LiDAR-inertial front end (LIO-SAM's image projection, feature extraction and mapping
// steps), scan by scan: the IMU since the last scan predicts the rotation (preintegrated gyro)
// and the registered velocity the translation, the scan
// is deskewed with the IMU's rotation and the predicted velocity, its edge and planar features
// are registered to a local map of recent keyframes, and the scan becomes a keyframe when it has
// moved 1 m or turned 0.2 rad since the last one. Where registration is degenerate the IMU's
// prediction holds in the unconstrained directions. Inputs are messages only.
//
// World frame: gravity-aligned (z up) at the first scan, origin at the body's first position,
// yaw zero there. Biases stay zero until the back end estimates them (SetImuState).

#include <Eigen/Geometry>
#include <deque>
#include <memory>
#include <vector>

#include "system/lio/features.hpp"
#include "system/lio/imu_preintegration.hpp"
#include "system/lio/scan_matcher.hpp"
#include "system/msgs/messages.hpp"

namespace sylva::lio {

// The front end's settings: the feature extractor's and the scan matcher's (system.front_end
// holds all of them, flat, under their own names) and its own.
struct OdometryConfig : FeatureConfig, MatcherConfig {
  ImuNoise imu_noise;
  double keyframe_m = 1.0, keyframe_rad = 0.2;  // LIO-SAM's defaults
  int local_map_keyframes = 20;  // the sliding window of sub-keyframes (T-Eq. 4.22-4.24)
  // Voxel-grid leaves for the scan's features and the local map (LIO-SAM's mapping leaves).
  double edge_leaf_m = 0.2, plane_leaf_m = 0.4;
  double scan_duration_s = 0.1;  // one revolution at 10 Hz
  // Translation prediction: false (default) at the velocity of the registered poses; true from
  // the accelerometer, which needs its bias estimated (the back end's job: uncorrected, a
  // 0.05 m/s^2 bias is 2.5 cm of error a second and the registration follows it).
  bool use_accelerometer = false;
  double velocity_smoothing = 0.5;  // weight of the previous velocity
  std::string Validate() const;     // "key: rule" for the first bad setting; empty when valid
};

struct ScanTiming {
  double deskew_ms = 0, features_ms = 0, match_ms = 0, map_ms = 0, total_ms = 0;
};

// A keyframe's deskewed, voxel-filtered features in the LiDAR frame: what its part of the local
// map and loop closure register against once its pose is known.
struct KeyframeFeatures {
  std::vector<Eigen::Vector3f> edges, planes;
};

struct ScanEstimate {
  msgs::TimeNs stamp_ns = 0;
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();
  bool keyframe = false;
  bool degenerate = false;
  bool registered = false;    // false: the pose is the IMU's prediction alone
  int edges = 0, planes = 0;  // features of the scan
  MatchResult match;
  ScanTiming timing;
  std::shared_ptr<const KeyframeFeatures> features;  // keyframes only
};

class LidarInertialOdometry {
 public:
  LidarInertialOdometry(const Eigen::Isometry3d& T_body_lidar, const OdometryConfig& config = {});

  // IMU samples in time order, in the same clock as the scans.
  void AddImu(const msgs::ImuSample& sample);
  // A scan whose IMU has arrived (samples up to the scan's end). Never returns a non-finite pose.
  ScanEstimate AddScan(const msgs::LidarScan& scan);

  const std::vector<ScanEstimate>& keyframes() const { return keyframes_; }
  int imu_rejected() const { return imu_rejected_; }

  // The back end's estimates of every keyframe so far (in keyframe order, right after the
  // last keyframe's scan): the local map is rebuilt from them and the current state moves with
  // the last keyframe. Non-finite poses are ignored.
  void CorrectKeyframes(const std::vector<Eigen::Isometry3d>& T_world_body);
  // The back end's velocity at the last keyframe (world) and IMU biases, used from the next scan.
  void SetImuState(const Eigen::Vector3d& v_world, const Eigen::Vector3d& bias_gyro,
                   const Eigen::Vector3d& bias_accel);

 private:
  void Initialise(msgs::TimeNs stamp);
  NavState Predict(msgs::TimeNs to) const;
  void RebuildMap();
  // The state after a scan registered (or not) at `T_world_body`, `dt` after the last state.
  NavState NextState(const NavState& predicted, const Eigen::Isometry3d& T_world_body,
                     bool registered, double dt) const;
  // Makes `e` a keyframe (taking `f`'s features) when it moved or turned far enough.
  void KeepIfKeyframe(ScanEstimate* e, ScanFeatures* f);

  Eigen::Isometry3d T_body_lidar_;
  OdometryConfig config_;
  std::deque<msgs::ImuSample> imu_;
  bool initialised_ = false;
  NavState state_;
  msgs::TimeNs state_stamp_ = 0;
  Eigen::Vector3d bias_gyro_ = Eigen::Vector3d::Zero(), bias_accel_ = Eigen::Vector3d::Zero();
  std::vector<ScanEstimate> keyframes_;
  std::deque<std::size_t> local_map_;  // indices into keyframes_ of the local map's keyframes
  PointMap edge_map_, plane_map_;
  bool map_dirty_ = false;
  int imu_rejected_ = 0;
};

}  // namespace sylva::lio
