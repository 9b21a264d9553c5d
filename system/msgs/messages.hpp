#pragma once
// The contract between a payload (simulated or real) and the stack. Messages carry only what the
// real sensor sends: no ground truth ever travels here (docs/design.md, "The ground-truth
// firewall").

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "system/msgs/time.hpp"

namespace sylva::msgs {

// One LiDAR return in the sensor frame at its own firing time.
struct LidarPoint {
  float x = 0, y = 0, z = 0;  // position in the sensor frame at firing time (m)
  float intensity = 0;        // calibrated reflectivity, 0..255
  std::uint16_t ring = 0;     // laser id (0..31 for the VLP-32C)
  float time_offset_s = 0;    // firing time minus scan stamp (s)
};

// One revolution of a spinning LiDAR.
struct LidarScan {
  TimeNs stamp_ns = 0;             // scan start in the LiDAR's clock
  std::string frame = "lidar";     // sensor frame name
  std::vector<LidarPoint> points;  // in firing order
};

enum class ImageKind : std::uint8_t { kRgb, kNir, kDepth };

struct Image {
  TimeNs stamp_ns = 0;    // mid-exposure in the camera's clock
  std::string camera_id;  // "stereo_left", "stereo_right", "multispectral"
  ImageKind kind = ImageKind::kRgb;
  int width = 0, height = 0, channels = 0;
  std::vector<std::uint8_t> data;  // row-major, interleaved channels (height x width x channels)
};

struct ImuSample {
  TimeNs stamp_ns = 0;                                   // IMU clock
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();  // specific force, IMU frame (m/s^2)
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();  // angular rate, IMU frame (rad/s)
};

struct GnssFix {
  TimeNs stamp_ns = 0;                                         // receiver clock
  double latitude_deg = 0, longitude_deg = 0, altitude_m = 0;  // WGS84, ellipsoidal height
  int quality = 0;     // GGA fix quality (0 none, 1 GPS, 2 DGPS, 4 RTK fixed, 5 float)
  int satellites = 0;  // satellites used
  double hdop = 0;     // horizontal dilution of precision
  Eigen::Vector3d sigma_enu_m = Eigen::Vector3d::Zero();  // GST 1-sigma east, north, up (m)
  std::string nmea;  // the raw sentences of this epoch, CR LF separated
};

struct PpsEdge {
  TimeNs stamp_ns = 0;  // rising edge, in the clock of the device that latched it
  std::string device;   // which device latched it
};

struct CameraIntrinsics {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // pixels
  std::array<double, 5> distortion{};     // k1 k2 p1 p2 k3 (OpenCV radtan)
};

// Extrinsics are T_body_sensor: sensor frame expressed in the body (= IMU) frame.
struct Calibration {
  Eigen::Isometry3d T_body_lidar = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_body_cam_left = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_body_cam_right = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_body_multispectral = Eigen::Isometry3d::Identity();
  CameraIntrinsics cam_left, cam_right, multispectral;
  std::vector<double> beam_elevation_deg;  // per laser id
  std::vector<double> beam_azimuth_deg;    // per laser id, offset from the block azimuth
};

}  // namespace sylva::msgs
