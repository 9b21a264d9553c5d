#pragma once
// The simulated payload's sensors as a scenario sets them (YAML `sim`): the LiDAR and its mount,
// the IMU, the GNSS receiver, the device clocks, the sync board and the cameras with their mounts.

#include <Eigen/Geometry>
#include <string>

#include "sim/sensors/camera.hpp"
#include "sim/sensors/clock.hpp"
#include "sim/sensors/gnss.hpp"
#include "sim/sensors/imu.hpp"
#include "sim/sensors/lidar.hpp"
#include "sim/sensors/sync_board.hpp"

namespace sylva::sim {

// Stereo pair (Alvium 1800 U-2040c, 8.5 mm) and multispectral (Survey3W R-G-NIR) cameras.
struct CamerasConfig {
  bool enabled = false;  // rendering costs ~70 ms a frame on one core of this CPU: opt in
  CameraConfig stereo;
  double stereo_rate_hz = 10;
  double baseline_m = 0.25;
  CameraConfig multispectral;
  double multispectral_rate_hz = 15;
};

// Camera frame (OpenCV: x right, y down, z forward) at `position_m` in the body frame, looking
// along body x.
Eigen::Isometry3d CameraMount(const Eigen::Vector3d& position_m);

// T_body_camera of the payload's cameras: the stereo pair 10 cm ahead of the IMU, the baseline
// apart across body y, 5 cm below; the multispectral camera between them, 10 cm below.
struct CameraMounts {
  Eigen::Isometry3d left, right, multispectral;
};
CameraMounts PayloadCameraMounts(const CamerasConfig& cameras);

// The simulated payload's sensors.
struct SensorsConfig {
  LidarConfig lidar;
  Eigen::Vector3d lidar_position_m = Eigen::Vector3d(0, 0, 0.1);  // in the body (IMU) frame
  Eigen::Vector3d lidar_rpy_deg = Eigen::Vector3d::Zero();  // roll, pitch, yaw in the body frame
  ImuConfig imu;
  GnssConfig gnss;
  std::string gnss_start_utc = "2024-06-01T10:00:00Z";  // UTC at t = 0
  // Device clocks (thesis: LiDAR and receiver locked to PPS; two chrony-disciplined computers).
  ClockConfig lidar_clock{0, 0, 1e-6, {}};
  ClockConfig imu_clock{0, 0, 1e-6, {}};
  ClockConfig gnss_clock{0, 0, 0, {}};
  ClockConfig nuc_clock{0.004, 2, 2e-5, {}};       // LiDAR, IMU and SLAM computer
  ClockConfig jetson_clock{-0.011, -3, 5e-5, {}};  // camera computer
  SyncBoardConfig sync_board;                      // PPS + RMC to the computers
  CamerasConfig cameras;
};

// T_body_lidar from the mount position and roll-pitch-yaw.
Eigen::Isometry3d LidarMount(const SensorsConfig& sensors);

}  // namespace sylva::sim
