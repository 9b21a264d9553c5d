#include "system/lio/deskew.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "system/lio/so3.hpp"
#include "system/msgs/time.hpp"

namespace sylva::lio {

ScanMotion::ScanMotion(const std::vector<msgs::ImuSample>& imu, msgs::TimeNs stamp,
                       double duration_s, const Eigen::Vector3d& gyro_bias,
                       const Eigen::Vector3d& velocity_body, const Eigen::Isometry3d& T_body_lidar)
    : v_body_(velocity_body), T_body_lidar_(T_body_lidar) {
  t_.push_back(0.0);
  q_.push_back(Eigen::Quaterniond::Identity());
  // The sample in force at the stamp, then each later one until the scan's end.
  covered_ = !imu.empty() && imu.front().stamp_ns <= stamp &&
             imu.back().stamp_ns >= stamp + msgs::SecondsToNs(duration_s);
  auto it =
      std::upper_bound(imu.begin(), imu.end(), stamp,
                       [](msgs::TimeNs t, const msgs::ImuSample& s) { return t < s.stamp_ns; });
  if (it != imu.begin()) --it;
  double t = 0;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (; it != imu.end() && t < duration_s; ++it) {
    const double next = std::next(it) == imu.end()
                            ? duration_s
                            : msgs::NsToSeconds(std::next(it)->stamp_ns - stamp);
    if (next <= t) continue;
    const double until = std::min(next, duration_s);
    const Eigen::Vector3d w = it->gyro_radps - gyro_bias;
    if (!w.allFinite()) continue;
    q = (q * Eigen::Quaterniond(Exp(w * (until - t)))).normalized();
    t = until;
    t_.push_back(t);
    q_.push_back(q);
  }
}

Eigen::Isometry3d ScanMotion::LidarAt(double t) const {
  // Rotation: slerp between knots (held beyond the last); translation: constant velocity.
  Eigen::Quaterniond q = q_.back();
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  if (it == t_.begin()) {
    q = q_.front();
  } else if (it != t_.end()) {
    const std::size_t k = static_cast<std::size_t>(it - t_.begin());
    const double w = (t - t_[k - 1]) / (t_[k] - t_[k - 1]);
    q = q_[k - 1].slerp(w, q_[k]);
  }
  Eigen::Isometry3d T_body = Eigen::Isometry3d::Identity();
  T_body.linear() = q.toRotationMatrix();
  T_body.translation() = v_body_ * t;
  return T_body_lidar_.inverse() * T_body * T_body_lidar_;
}

msgs::LidarScan Deskew(const msgs::LidarScan& scan, const ScanMotion& motion, DeskewStats* stats) {
  msgs::LidarScan out;
  out.stamp_ns = scan.stamp_ns;
  out.frame = scan.frame;
  out.points.reserve(scan.points.size());
  DeskewStats s;
  // Points of one firing share its time: the transform is computed once per time.
  float cached_t = std::numeric_limits<float>::quiet_NaN();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (const msgs::LidarPoint& p : scan.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) ||
        !std::isfinite(p.time_offset_s)) {
      ++s.dropped;
      continue;
    }
    if (p.time_offset_s != cached_t)
      T = motion.LidarAt(p.time_offset_s), cached_t = p.time_offset_s;
    const Eigen::Vector3d q = T * Eigen::Vector3d(p.x, p.y, p.z);
    msgs::LidarPoint d = p;
    d.x = static_cast<float>(q.x());
    d.y = static_cast<float>(q.y());
    d.z = static_cast<float>(q.z());
    out.points.push_back(d);
    ++s.points;
  }
  if (stats) *stats = s;
  return out;
}

}  // namespace sylva::lio
