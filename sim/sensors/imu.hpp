#pragma once
// The VN-200 IMU: the true specific force and angular rate of the body (the IMU sits at the
// payload's centre of mass, which is the body frame: docs/sensors.md) plus the Kalibr
// continuous-time noise model: white noise of density sigma (per sample sigma / sqrt(dt)) and a
// bias random walk of density sigma_b (per step sigma_b * sqrt(dt)), a turn-on bias, scale factor
// and misalignment, rotor vibration and saturation.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "random/rng.hpp"
#include "sim/flight/ground_truth.hpp"
#include "system/msgs/messages.hpp"

namespace sylva::sim {

struct ImuAxisNoise {
  double noise_density = 0;           // white noise, units/sqrt(Hz)
  double random_walk = 0;             // bias random walk, units/s/sqrt(Hz)
  double turn_on_sigma = 0;           // bias at power-on (1 sigma), units
  double scale_sigma_ppm = 0;         // scale factor error (1 sigma), ppm
  double misalignment_sigma_rad = 0;  // axis misalignment (1 sigma), rad
  double saturation = 0;              // measurement range +-, units
};

struct ImuConfig {
  double rate_hz = 400;
  // VN-200 (docs/sensors.md): accel 0.14 mg/sqrt(Hz), bias random walk ~5e-5 m/s^3/sqrt(Hz), +-16
  // g.
  ImuAxisNoise accel{1.372e-3, 5e-5, 0.02, 500, 1e-3, 16 * 9.80665};
  // Gyro 0.0035 deg/s/sqrt(Hz); in-run bias stability < 10 deg/h read as a random walk of
  // 2e-5 rad/s^2/sqrt(Hz); +-2000 deg/s.
  ImuAxisNoise gyro{6.109e-5, 2e-5, 1e-3, 500, 1e-3, 2000 * M_PI / 180};
  // Rotor vibration: sinusoids at these frequencies (Hz) with these amplitudes (m/s^2, rad/s).
  std::vector<double> vibration_hz = {75, 150};
  double vibration_accel_mps2 = 0.3;
  double vibration_gyro_radps = 0.005;
  std::string Validate() const;  // empty when valid
};

// Truth for one sample: what an ideal IMU would read, and the biases in effect.
struct ImuTruth {
  msgs::TimeNs t_ns = 0;
  Eigen::Vector3d specific_force = Eigen::Vector3d::Zero(), angular_rate = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero(), gyro_bias = Eigen::Vector3d::Zero();
};

struct ImuRecord {
  std::vector<msgs::ImuSample> samples;  // what the sensor sends
  std::vector<ImuTruth> truth;           // Truth channel, same order
  long saturated = 0;                    // samples with an axis clipped at the range
};

// Specific force (IMU frame) of a body state: R_world_body^T (a - g), g = (0, 0, -kGravity).
Eigen::Vector3d SpecificForce(const BodyState& s);

// The IMU as a stream: one call per sample, in time order (the bias walk advances per call).
class ImuSimulator {
 public:
  ImuSimulator(const ImuConfig& config, std::uint64_t seed);  // throws std::invalid_argument
  // The measurement for the body state `s` (its t_ns stamps the sample); `clipped` is set when an
  // axis hit the measurement range.
  msgs::ImuSample Sample(const BodyState& s, ImuTruth* truth, bool* clipped);

 private:
  struct Tone {
    double omega, phase_a, phase_g;
    Eigen::Vector3d dir_a, dir_g;
  };
  ImuConfig config_;
  random::Rng noise_;
  Eigen::Vector3d ba_, bg_;
  Eigen::Matrix3d Ma_, Mg_;
  std::vector<Tone> tones_;
  double wa_, wg_, rwa_, rwg_;
};

// Simulates the IMU over a trajectory, sampling at rate_hz from its first state. Same
// (config, seed, trajectory) gives the same record.
ImuRecord SimulateImu(const Trajectory& truth, const ImuConfig& config, std::uint64_t seed);

}  // namespace sylva::sim
