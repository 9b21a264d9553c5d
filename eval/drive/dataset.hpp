#pragma once
// Reading a dataset folder as `sylva export` writes it (or as a converted real recording would
// be laid out): the LiDAR scans from velodyne_pcd/*.pcd (fields x y z intensity ring time) with
// their stamps from times.txt, the IMU from imu.csv, GNSS fixes from gnss.csv when present,
// T_body_lidar from calib.yaml, and gt.tum when present. Bad files give a ConfigError naming the
// file and the line or byte offset.

#include <optional>
#include <string>
#include <vector>

#include "eval/metrics/tum.hpp"
#include "system/msgs/messages.hpp"

namespace sylva::eval {

// One binary PCD file with at least the fields x y z (float32); intensity, ring (uint16) and
// time (float32, seconds from the scan start) when present.
msgs::LidarScan ReadPcd(const std::string& path);

struct Dataset {
  std::string dir;
  std::vector<std::string> scan_files;       // sorted
  std::vector<msgs::TimeNs> scan_stamps_ns;  // times.txt, one per scan file
  // The LiDAR's revolution from the scan stamps (their median spacing); 0 when there are fewer
  // than two scans or it is outside 0.04-0.25 s.
  double scan_period_s = 0;
  std::vector<msgs::ImuSample> imu;
  std::vector<msgs::GnssFix> gnss;  // gnss.csv when present (fixes, receiver clock)
  Eigen::Isometry3d T_body_lidar = Eigen::Isometry3d::Identity();
  std::optional<std::vector<TumPose>> ground_truth;
};

Dataset OpenDataset(const std::string& dir);

}  // namespace sylva::eval
