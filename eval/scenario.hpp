#pragma once
// A scenario: which forest, which flight, which airframe and payload, which seed. Loaded from
// YAML with strict validation (file, line and key in every error) and `--set` overrides;
// written back fully resolved.

#include <cstdint>
#include <string>
#include <vector>

#include "scenes/stand.hpp"
#include "sim/camera.hpp"
#include "sim/controller.hpp"
#include "sim/clock.hpp"
#include "sim/flight_plan.hpp"
#include "sim/gnss.hpp"
#include "sim/imu.hpp"
#include "sim/lidar.hpp"
#include "sim/perturbation.hpp"
#include "sim/sync_board.hpp"
#include "sim/uav.hpp"
#include "system/graph/lio_sam.hpp"

namespace sylva::eval {

struct SceneSource {
  std::string stand = "mixed_broadleaf";   // a built-in stand type (ignored with `file`)
  std::array<double, 2> size_m{100, 100};  // the default 1 ha forest
  std::string file;                        // a scene.json to load instead of generating
  scenes::StandConfig params = scenes::StandPreset("mixed_broadleaf");  // stand overrides
};

struct PayloadConfig {
  double mount_pitch_deg = 30;   // SPEC.md: payload pitched 30 degrees (brackets in 15 deg steps)
};

// Stereo pair (Alvium 1800 U-2040c, 8.5 mm) and multispectral (Survey3W R-G-NIR) cameras.
struct CamerasConfig {
  bool enabled = false;            // rendering costs ~70 ms a frame on one core of this CPU: opt in
  sim::CameraConfig stereo;
  double stereo_rate_hz = 10;
  double baseline_m = 0.25;
  sim::CameraConfig multispectral;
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
  sim::LidarConfig lidar;
  Eigen::Vector3d lidar_position_m = Eigen::Vector3d(0, 0, 0.1);  // in the body (IMU) frame
  Eigen::Vector3d lidar_rpy_deg = Eigen::Vector3d::Zero();         // roll, pitch, yaw in the body frame
  sim::ImuConfig imu;
  sim::GnssConfig gnss;
  std::string gnss_start_utc = "2024-06-01T10:00:00Z";            // UTC at t = 0
  // Device clocks (thesis: LiDAR and receiver locked to PPS; two chrony-disciplined computers).
  sim::ClockConfig lidar_clock{0, 0, 1e-6, {}};
  sim::ClockConfig imu_clock{0, 0, 1e-6, {}};
  sim::ClockConfig gnss_clock{0, 0, 0, {}};
  sim::ClockConfig nuc_clock{0.004, 2, 2e-5, {}};       // LiDAR, IMU and SLAM computer
  sim::ClockConfig jetson_clock{-0.011, -3, 5e-5, {}};  // camera computer
  sim::SyncBoardConfig sync_board;                      // PPS + RMC to the computers
  CamerasConfig cameras;
};

// The system under test, as `sylva run` drives it.
struct SystemConfig {
  bool enabled = true;           // false: simulate and write the truth only
  graph::StackConfig stack;      // keys: system.front_end, back_end, odometry_factors, imu_factors, gps, loop_closure
};

struct OutputConfig {
  double gt_rate_hz = 100;       // rate of gt.tum (the simulation keeps 1 kHz internally)
};

struct Scenario {
  std::string name = "default";
  std::uint64_t seed = 1;
  double duration_s = 0;         // 0: the whole flight plan
  SceneSource scene;
  sim::FlightPlanConfig flight;
  sim::ControllerGains controller;
  sim::UavConfig uav;
  PayloadConfig payload;
  SensorsConfig sensors;         // YAML key `sim`
  std::vector<sim::Perturbation> perturb;  // applied in order, each in its window
  SystemConfig system;
  OutputConfig output;
};

// T_body_lidar from the scenario's mount position and roll-pitch-yaw.
Eigen::Isometry3d LidarMount(const SensorsConfig& sensors);

// The built-in default: the default 1 ha mixed_broadleaf forest with understory, flown by an
// over-canopy lawn-mower, with `overrides` ("key.path=value") applied.
Scenario DefaultScenario(const std::vector<std::string>& overrides = {});

// Reads and validates a scenario file; throws ConfigError naming file, line and key.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});

// Parses YAML text (`source_name` is used in messages; `default_name` names a scenario that
// has no `name` key, after overrides).
Scenario ParseScenario(const std::string& yaml_text, const std::string& source_name,
                       const std::vector<std::string>& overrides = {}, const std::string& default_name = "");

// The fully resolved scenario as YAML (every key, defaults included); parsing it gives the same.
std::string ScenarioToYaml(const Scenario& scenario);

}  // namespace sylva::eval
