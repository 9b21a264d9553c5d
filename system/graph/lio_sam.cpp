#include "system/graph/lio_sam.hpp"

#include <chrono>

namespace sylva::graph {

std::string StackConfig::Validate() const {
  if (std::string e = front_end.Validate(); !e.empty()) return "front_end." + e;
  return back_end.Validate();
}

namespace {

// Without the back end nobody estimates the accelerometer bias: the front end then predicts
// translation at the registered velocity instead.
StackConfig Resolved(StackConfig c) {
  if (!c.back_end.enabled || !c.back_end.imu_factors.enabled) c.front_end.use_accelerometer = false;
  return c;
}

}  // namespace

LioSam::LioSam(const Eigen::Isometry3d& T_body_lidar, const StackConfig& config)
    : config_(Resolved(config)),
      front_(T_body_lidar, config_.front_end),
      back_(T_body_lidar, config_.back_end) {}

void LioSam::AddImu(const msgs::ImuSample& sample) {
  front_.AddImu(sample);
  if (config_.back_end.enabled) back_.AddImu(sample);
}

void LioSam::AddGnss(const msgs::GnssFix& fix) {
  if (config_.back_end.enabled) back_.AddGnss(fix);
}

StackScan LioSam::AddScan(const msgs::LidarScan& scan) {
  StackScan out;
  out.front = front_.AddScan(scan);
  if (out.front.keyframe && config_.back_end.enabled) {
    const auto t0 = std::chrono::steady_clock::now();
    KeyframeInput in;
    in.stamp_ns = out.front.stamp_ns;
    in.T_world_body = out.front.T_world_body;
    in.v_world = out.front.v_world;
    in.degenerate = out.front.degenerate || !out.front.registered;
    if (out.front.registered) in.registration_hessian = out.front.match.hessian;
    in.features = out.front.features;
    const auto& kf = front_.keyframes();
    if (kf.size() >= 2) {
      in.has_previous = true;
      in.T_previous = kf[kf.size() - 2].T_world_body;  // as corrected by the back end
    }
    out.back = back_.AddKeyframe(in);
    if (out.back.changed) {
      front_.CorrectKeyframes(back_.Poses());
      if (config_.back_end.imu_factors.enabled)
        front_.SetImuState(back_.LastVelocity(), back_.LastBiasGyro(), back_.LastBiasAccel());
    }
    out.back_end_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  out.total_ms = out.front.timing.total_ms + out.back_end_ms;
  return out;
}

std::vector<std::pair<msgs::TimeNs, Eigen::Isometry3d>> LioSam::Keyframes() const {
  std::vector<std::pair<msgs::TimeNs, Eigen::Isometry3d>> out;
  if (config_.back_end.enabled) {
    const auto stamps = back_.Stamps();
    const auto poses = back_.Poses();
    for (std::size_t k = 0; k < poses.size(); ++k) out.emplace_back(stamps[k], poses[k]);
  } else {
    for (const auto& e : front_.keyframes()) out.emplace_back(e.stamp_ns, e.T_world_body);
  }
  return out;
}

}  // namespace sylva::graph
