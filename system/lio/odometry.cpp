#include "system/lio/odometry.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

#include "system/lio/deskew.hpp"
#include "system/lio/so3.hpp"
#include "system/msgs/time.hpp"

namespace sylva::lio {

std::string OdometryConfig::Validate() const {
  const std::pair<const char*, double> positive[] = {{"keyframe_m", keyframe_m},
                                                     {"keyframe_rad", keyframe_rad},
                                                     {"edge_leaf_m", edge_leaf_m},
                                                     {"plane_leaf_m", plane_leaf_m}};
  for (const auto& [key, v] : positive) {
    if (!(v > 0 && std::isfinite(v))) return std::string(key) + ": must be a positive number";
  }
  if (local_map_keyframes < 1) return "local_map_keyframes: must be at least 1";
  if (std::string e = MatcherConfig::Validate(); !e.empty()) return e;
  return FeatureConfig::Validate();
}
namespace {

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

Eigen::Isometry3d Pose(const NavState& s) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = s.R;
  T.translation() = s.p;
  return T;
}

}  // namespace

LidarInertialOdometry::LidarInertialOdometry(const Eigen::Isometry3d& T_body_lidar,
                                             const OdometryConfig& config)
    : T_body_lidar_(T_body_lidar), config_(config), edge_map_(1.0), plane_map_(1.0) {}

void LidarInertialOdometry::AddImu(const msgs::ImuSample& s) {
  if (!s.accel_mps2.allFinite() || !s.gyro_radps.allFinite() ||
      (!imu_.empty() && s.stamp_ns <= imu_.back().stamp_ns)) {
    ++imu_rejected_;
    return;
  }
  imu_.push_back(s);
}

void LidarInertialOdometry::Initialise(msgs::TimeNs stamp) {
  // Roll and pitch from the mean specific force of the samples up to the first scan (the UAV is
  // assumed near hover there), or up to its end when a recording starts with the scan and has
  // (almost) no samples before it; yaw zero.
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  int n = 0;
  for (const msgs::TimeNs until : {stamp, stamp + msgs::SecondsToNs(config_.scan_duration_s)}) {
    f.setZero();
    n = 0;
    for (const auto& s : imu_) {
      if (s.stamp_ns > until) break;
      f += s.accel_mps2;
      ++n;
    }
    if (n >= 20) break;
  }
  state_ = NavState{};
  if (n > 0 && f.norm() > 1e-6) {
    // R maps body to world with R (f / |f|) = z (specific force points up at rest).
    state_.R = Eigen::Quaterniond::FromTwoVectors(f.normalized(), Eigen::Vector3d::UnitZ())
                   .toRotationMatrix();
  }
  state_stamp_ = stamp;
  initialised_ = true;
}

NavState LidarInertialOdometry::Predict(msgs::TimeNs to) const {
  const ImuPreintegration pre =
      PreintegrateHeld(imu_, state_stamp_, to, bias_gyro_, bias_accel_, config_.imu_noise);
  if (pre.samples() == 0) return state_;
  if (config_.use_accelerometer)
    return pre.Predict(state_, bias_gyro_, bias_accel_, GravityVector());
  // Rotation from the gyro; translation at the registered velocity (constant-velocity model).
  NavState next = state_;
  next.R = state_.R * pre.CorrectedDeltaR(bias_gyro_);
  next.p = state_.p + state_.v * pre.dt();
  return next;
}

void LidarInertialOdometry::RebuildMap() {
  edge_map_ = PointMap(1.0);
  plane_map_ = PointMap(1.0);
  std::vector<Eigen::Vector3f> edges, planes;
  for (const std::size_t k : local_map_) {
    const Eigen::Isometry3f T = (keyframes_[k].T_world_body * T_body_lidar_).cast<float>();
    for (const auto& p : keyframes_[k].features->edges) edges.push_back(T * p);
    for (const auto& p : keyframes_[k].features->planes) planes.push_back(T * p);
  }
  for (const auto& p : VoxelDownsample(edges, config_.edge_leaf_m)) edge_map_.Add(p);
  for (const auto& p : VoxelDownsample(planes, config_.plane_leaf_m)) plane_map_.Add(p);
}

// New state: the registered pose; velocity from the motion since the last state (the
// prediction's where no time has passed).
NavState LidarInertialOdometry::NextState(const NavState& predicted,
                                          const Eigen::Isometry3d& T_world_body, bool registered,
                                          double dt) const {
  NavState next = predicted;
  next.R = T_world_body.linear();
  next.p = T_world_body.translation();
  if (dt > 1e-3 && registered) {
    // Smoothed finite difference of the registered positions (3 cm range noise over 0.1 s
    // would otherwise make the velocity jitter by tenths of a m/s).
    if (config_.use_accelerometer) {
      // The IMU's velocity, nudged by the registration's correction of the predicted position
      // (nothing in directions the registration left to the prediction).
      next.v = predicted.v + (1 - config_.velocity_smoothing) * ((next.p - predicted.p) / dt);
    } else {
      next.v = (1 - config_.velocity_smoothing) * ((next.p - state_.p) / dt) +
               config_.velocity_smoothing * state_.v;
    }
  }
  if (!next.R.allFinite() || !next.p.allFinite() || !next.v.allFinite()) return predicted;
  return next;
}

// Keyframe: first scan, or moved 1 m / turned 0.2 rad since the last keyframe.
void LidarInertialOdometry::KeepIfKeyframe(ScanEstimate* e, ScanFeatures* f) {
  bool keyframe = keyframes_.empty();
  if (!keyframe) {
    const Eigen::Isometry3d d = keyframes_.back().T_world_body.inverse() * e->T_world_body;
    keyframe = d.translation().norm() >= config_.keyframe_m ||
               Log(d.linear()).norm() >= config_.keyframe_rad;
  }
  if (!keyframe) return;
  e->keyframe = true;
  auto kf = std::make_shared<KeyframeFeatures>();
  kf->edges = std::move(f->edges);
  kf->planes = std::move(f->planes);
  e->features = std::move(kf);
  keyframes_.push_back(*e);
  local_map_.push_back(keyframes_.size() - 1);
  while (static_cast<int>(local_map_.size()) > config_.local_map_keyframes) local_map_.pop_front();
  map_dirty_ = true;  // rebuilt before the next registration (after any back-end correction)
}

ScanEstimate LidarInertialOdometry::AddScan(const msgs::LidarScan& scan) {
  const auto t0 = std::chrono::steady_clock::now();
  ScanEstimate e;
  e.stamp_ns = scan.stamp_ns;
  if (!initialised_) Initialise(scan.stamp_ns);

  // Predict to the scan stamp, then deskew with the IMU's rotation over the scan.
  const NavState predicted = Predict(scan.stamp_ns);
  auto t = std::chrono::steady_clock::now();
  const ScanMotion motion(std::vector<msgs::ImuSample>(imu_.begin(), imu_.end()), scan.stamp_ns,
                          config_.scan_duration_s, bias_gyro_,
                          predicted.R.transpose() * predicted.v, T_body_lidar_);
  const msgs::LidarScan deskewed = Deskew(scan, motion);
  e.timing.deskew_ms = MsSince(t);
  t = std::chrono::steady_clock::now();
  ScanFeatures f = ExtractFeatures(deskewed, config_);
  f.edges = VoxelDownsample(f.edges, config_.edge_leaf_m);
  f.planes = VoxelDownsample(f.planes, config_.plane_leaf_m);
  e.edges = static_cast<int>(f.edges.size());
  e.planes = static_cast<int>(f.planes.size());
  e.timing.features_ms = MsSince(t);

  // Register against the local map (the first scan starts it).
  Eigen::Isometry3d T_world_body = Pose(predicted);
  if (map_dirty_) {  // a new keyframe or a back-end correction since the last scan
    t = std::chrono::steady_clock::now();
    RebuildMap();
    map_dirty_ = false;
    e.timing.map_ms = MsSince(t);
  }
  t = std::chrono::steady_clock::now();
  if (!local_map_.empty()) {
    e.match = MatchScanToMap(f.edges, f.planes, edge_map_, plane_map_, T_world_body * T_body_lidar_,
                             config_);
    if (e.match.edge_matches + e.match.plane_matches >= 10 &&
        e.match.T_map_sensor.matrix().allFinite()) {
      T_world_body = e.match.T_map_sensor * T_body_lidar_.inverse();
      e.registered = true;
      e.degenerate = e.match.degenerate;
    }
  }
  e.timing.match_ms = MsSince(t);

  const NavState next = NextState(predicted, T_world_body, e.registered,
                                  msgs::NsToSeconds(scan.stamp_ns - state_stamp_));
  state_ = next;
  state_stamp_ = scan.stamp_ns;
  e.T_world_body = Pose(state_);
  e.v_world = state_.v;

  t = std::chrono::steady_clock::now();
  KeepIfKeyframe(&e, &f);
  e.timing.map_ms += MsSince(t);

  // IMU samples before the new state's stamp are spent (keep the one in force there).
  while (imu_.size() > 1 && imu_[1].stamp_ns <= state_stamp_) imu_.pop_front();
  e.timing.total_ms = MsSince(t0);
  return e;
}

void LidarInertialOdometry::CorrectKeyframes(const std::vector<Eigen::Isometry3d>& poses) {
  if (keyframes_.empty()) return;
  const Eigen::Isometry3d last_before = keyframes_.back().T_world_body;
  bool map_moved = false;
  const std::size_t n = std::min(poses.size(), keyframes_.size());
  for (std::size_t k = 0; k < n; ++k) {
    if (!poses[k].matrix().allFinite()) continue;
    const Eigen::Isometry3d d = keyframes_[k].T_world_body.inverse() * poses[k];
    const bool moved = d.translation().norm() > 1e-4 || Log(d.linear()).norm() > 1e-5;
    if (!moved) continue;
    keyframes_[k].T_world_body = poses[k];
    map_moved = map_moved || std::find(local_map_.begin(), local_map_.end(), k) != local_map_.end();
  }
  if (map_moved) map_dirty_ = true;
  // The current state moves rigidly with the last keyframe.
  const Eigen::Isometry3d C = keyframes_.back().T_world_body * last_before.inverse();
  NavState next = state_;
  next.R = Eigen::Quaterniond(C.linear() * state_.R).normalized().toRotationMatrix();
  next.p = C * state_.p;
  next.v = C.linear() * state_.v;
  if (next.R.allFinite() && next.p.allFinite() && next.v.allFinite()) state_ = next;
}

void LidarInertialOdometry::SetImuState(const Eigen::Vector3d& v, const Eigen::Vector3d& bg,
                                        const Eigen::Vector3d& ba) {
  if (!v.allFinite() || !bg.allFinite() || !ba.allFinite()) return;
  state_.v = v;
  bias_gyro_ = bg;
  bias_accel_ = ba;
}

}  // namespace sylva::lio
