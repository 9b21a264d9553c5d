#pragma once
// Deskewing (LIO-SAM's image projection step): a spinning LiDAR fires over a whole revolution
// while the UAV moves, so each point is in the sensor frame of its own firing time. Using the
// IMU's rotation (gyro minus bias, integrated) and the front end's velocity estimate, every
// point is brought into the sensor frame at the scan stamp.

#include <Eigen/Geometry>
#include <vector>

#include "system/msgs/messages.hpp"

namespace sylva::lio {

// The sensor's motion over a scan relative to its pose at the scan stamp.
class ScanMotion {
 public:
  // `imu`: samples in the scan's clock (time-synchronised), sorted; each holds until the next.
  // `velocity_body`: the body velocity at the scan stamp in the body frame (constant over the
  // scan). Beyond the IMU's samples the rotation is held (see covered()).
  ScanMotion(const std::vector<msgs::ImuSample>& imu, msgs::TimeNs scan_stamp_ns, double duration_s,
             const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& velocity_body,
             const Eigen::Isometry3d& T_body_lidar);

  // T_lidar(stamp) <- lidar(stamp + t): maps a point measured at offset t into the stamp's frame.
  Eigen::Isometry3d LidarAt(double t_offset_s) const;
  bool covered() const {
    return covered_;
  }  // IMU samples from before the stamp to past the scan's end

 private:
  std::vector<double> t_;              // knot times, offsets from the stamp (s)
  std::vector<Eigen::Quaterniond> q_;  // body(stamp) <- body(t)
  Eigen::Vector3d v_body_;
  Eigen::Isometry3d T_body_lidar_;
  bool covered_ = false;
};

struct DeskewStats {
  int points = 0;
  int dropped = 0;  // non-finite points
};

// The scan with every point in the LiDAR frame at the scan stamp (time offsets kept).
msgs::LidarScan Deskew(const msgs::LidarScan& scan, const ScanMotion& motion,
                       DeskewStats* stats = nullptr);

}  // namespace sylva::lio
