#include "sim/payload/sensors_config.hpp"

#include <cmath>

namespace sylva::sim {

Eigen::Isometry3d CameraMount(const Eigen::Vector3d& position_m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = Eigen::Vector3d(0, -1, 0);  // image right: body -y
  T.linear().col(1) = Eigen::Vector3d(0, 0, -1);  // image down: body -z
  T.linear().col(2) = Eigen::Vector3d(1, 0, 0);   // optical axis: body x
  T.translation() = position_m;
  return T;
}

CameraMounts PayloadCameraMounts(const CamerasConfig& c) {
  return {CameraMount({0.1, 0.5 * c.baseline_m, -0.05}),
          CameraMount({0.1, -0.5 * c.baseline_m, -0.05}), CameraMount({0.1, 0, -0.1})};
}

Eigen::Isometry3d LidarMount(const SensorsConfig& s) {
  const Eigen::Vector3d r = s.lidar_rpy_deg * (M_PI / 180.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = s.lidar_position_m;
  return T;
}

}  // namespace sylva::sim
