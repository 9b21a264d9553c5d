#pragma once
// TUM trajectory files: one pose per line, "t x y z qx qy qz qw" (seconds, metres, unit
// quaternion), the format of the TUM RGB-D benchmark and of evo.

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace sylva::eval {

struct TumPose {
  double t_s = 0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};

void WriteTum(const std::vector<TumPose>& poses, const std::string& path);  // throws on I/O
std::vector<TumPose> ReadTum(const std::string& path);  // throws ConfigError naming file:line

}  // namespace sylva::eval
