#pragma once
// The VLP-32C LiDAR simulator. Every firing is cast from the sensor pose at its own time, so a
// scan is motion-distorted as a real one is; points are in the sensor frame at their firing
// time. Range noise, min/max range, intensity from reflectivity, incidence and range, a dropout
// that depends on return strength, and a dual-return mode in which a beam of finite divergence
// through foliage yields strongest and last returns. Truth (instance, class, true range) per
// point goes beside the message, never into it.
//
// Sensor frame (as the ROS velodyne driver): x forward (azimuth 0), y left, z up (spin axis);
// the head turns clockwise seen from above, so azimuth a gives direction
// (cos e cos a, -cos e sin a, sin e) for a laser at elevation e.

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "random/rng.hpp"
#include "scenes/forest.hpp"
#include "sim/flight/ground_truth.hpp"
#include "sim/world/agents.hpp"
#include "sim/world/world.hpp"
#include "system/msgs/messages.hpp"

namespace sylva::sim {

struct LidarConfig {
  double rotation_hz = 10;  // 5..20 Hz (300..1200 rpm)
  double min_range_m = 1.0;
  double max_range_m = 200;             // VLP-32C: 200 m
  double range_sigma_m = 0.015;         // +-3 cm accuracy read as 2 sigma
  double intensity_half_range_m = 100;  // intensity falls to half at this range
  double dropout_strength_scale =
      0.02;                      // P(detect) = 1 - exp(-s / scale), s = rho cos(i) (100 m / r)^2
  bool dual_return = false;      // strongest + last (VLP-32C return mode 0x39)
  double divergence_mrad = 3.0;  // beam divergence (full angle) for dual returns
  Eigen::Isometry3d T_body_lidar = Eigen::Isometry3d::Identity();
  std::string Validate() const;  // empty when valid
};

// The sigma of a range measured at `range_m`: the ranging sigma and white noise of
// `range_noise_pct` % of the range, added in quadrature (the paper's range noise; a noise
// perturbation's `range_noise_pct`, sim/perturb).
double RangeNoiseSigma(double sigma_m, double range_noise_pct, double range_m);

struct LidarPointTruth {
  std::uint32_t object_id = 0;  // 0 = terrain
  scenes::SemanticClass cls = scenes::SemanticClass::kGround;
  float true_range_m = 0;
  std::uint8_t return_kind = 0;  // 0 strongest (single), 1 strongest, 2 last (dual)
};

struct LidarStats {
  long rays = 0, returns = 0;
  long out_of_range = 0;  // no surface within max range, or closer than min range
  long dropped = 0;       // too weak a return (dropout model)
};

struct LidarFrame {
  msgs::LidarScan scan;                // what the sensor sends
  std::vector<LidarPointTruth> truth;  // one per point, same order (Truth channel)
  LidarStats stats;
  msgs::TimeNs true_stamp_ns = 0;  // true time of the first firing
};

class LidarSimulator {
 public:
  // Throws std::invalid_argument when the config is invalid.
  LidarSimulator(const World& world, const LidarConfig& config, std::uint64_t seed);

  // Scan `index` covers true times [index, index + 1) / rotation_hz of the firing schedule, which
  // runs continuously from t = 0 (the first firing of the flight). Thread-safe; each scan has its
  // own random stream, so scans can be made in any order or in parallel with identical results.
  // `agents` (optional): people or animals walking through the scene (dynamic_agents).
  LidarFrame Scan(const Trajectory& truth, int index,
                  const std::vector<AgentSet>* agents = nullptr) const;

  // Number of whole scans that fit in a trajectory.
  int ScanCount(const Trajectory& truth) const;

  // Direction of a laser at a head azimuth, in the sensor frame (unit).
  static Eigen::Vector3d BeamDirection(double elevation_deg, double azimuth_deg);

  const LidarConfig& config() const { return config_; }

 private:
  struct Return {
    double range;
    double strength;  // rho cos(i) falloff, for intensity and dropout
    std::uint32_t object;
    scenes::SemanticClass cls;
  };
  static void MergeEchoes(std::vector<Return>* returns, std::vector<Return>* merged);
  void Emit(const Return& r, double measured, const Eigen::Vector3d& dir, int laser, double t_off,
            std::uint8_t kind, LidarFrame* frame) const;
  // The points of one firing from its returns (merged and sorted by range in dual mode): the
  // strongest, in dual mode also the last, each kept or dropped by its strength and its range
  // measured with noise, from `rng`; `emit` is a buffer kept between firings.
  void EmitFiring(const std::vector<Return>& returns, const Eigen::Vector3d& dir_sensor, int laser,
                  double t_off, random::Rng* rng,
                  std::vector<std::pair<const Return*, std::uint8_t>>* emit,
                  LidarFrame* frame) const;

  const World& world_;
  LidarConfig config_;
  std::uint64_t seed_;
  std::vector<double> part_reflectivity_;  // per global part index
  std::vector<scenes::SemanticClass> part_class_;
  double terrain_reflectivity_ = 0;
};

}  // namespace sylva::sim
