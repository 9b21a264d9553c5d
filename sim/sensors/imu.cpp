#include "sim/sensors/imu.hpp"

#include <cmath>
#include <stdexcept>

#include "random/rng.hpp"
#include "sim/flight/controller.hpp"

namespace sylva::sim {
namespace {

std::string ValidateAxis(const char* name, const ImuAxisNoise& a) {
  auto bad = [&](const char* field, const char* rule) {
    return std::string(name) + "." + field + ": " + rule;
  };
  if (!(a.noise_density >= 0)) return bad("noise_density", "must be >= 0");
  if (!(a.random_walk >= 0)) return bad("random_walk", "must be >= 0");
  if (!(a.turn_on_sigma >= 0)) return bad("turn_on_sigma", "must be >= 0");
  if (!(a.scale_sigma_ppm >= 0 && a.scale_sigma_ppm <= 1e5))
    return bad("scale_sigma_ppm", "must be in [0, 1e5]");
  if (!(a.misalignment_sigma_rad >= 0 && a.misalignment_sigma_rad <= 0.1))
    return bad("misalignment_sigma_rad", "must be in [0, 0.1]");
  if (!(a.saturation > 0)) return bad("saturation", "must be > 0");
  return {};
}

Eigen::Vector3d Gaussian3(random::Rng* rng, double sigma) {
  return {rng->Normal(0, sigma), rng->Normal(0, sigma), rng->Normal(0, sigma)};
}

// Turn-on imperfections of one triad: (I + scale) * (I + misalignment), drawn once.
Eigen::Matrix3d Imperfection(const ImuAxisNoise& a, random::Rng* rng) {
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 3; ++i) S(i, i) += rng->Normal(0, a.scale_sigma_ppm * 1e-6);
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (i != j) M(i, j) = rng->Normal(0, a.misalignment_sigma_rad);
    }
  }
  return S * M;
}

int Clip(Eigen::Vector3d* v, double limit) {
  int clipped = 0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs((*v)[i]) > limit) (*v)[i] = std::copysign(limit, (*v)[i]), clipped = 1;
  }
  return clipped;
}

}  // namespace

std::string ImuConfig::Validate() const {
  if (!(rate_hz >= 10 && rate_hz <= 1000))
    return "rate_hz: must be in [10, 1000] (the truth is 1 kHz)";
  if (std::string e = ValidateAxis("accel", accel); !e.empty()) return e;
  if (std::string e = ValidateAxis("gyro", gyro); !e.empty()) return e;
  for (double f : vibration_hz) {
    if (!(f > 0 && f < rate_hz / 2))
      return "vibration_hz: each frequency must be in (0, rate_hz / 2)";
  }
  if (!(vibration_accel_mps2 >= 0 && vibration_gyro_radps >= 0))
    return "vibration_accel_mps2: amplitudes must be >= 0";
  return {};
}

Eigen::Vector3d SpecificForce(const BodyState& s) {
  return s.q_world_body.conjugate() * (s.a_world + Eigen::Vector3d(0, 0, kGravity));
}

ImuSimulator::ImuSimulator(const ImuConfig& c, std::uint64_t seed)
    : config_(c), noise_(random::Rng(seed, "sim.imu").Fork("noise")) {
  if (std::string e = c.Validate(); !e.empty()) throw std::invalid_argument("imu." + e);
  const random::Rng root(seed, "sim.imu");
  random::Rng turn_on = root.Fork("turn_on"), vib = root.Fork("vibration");
  ba_ = Gaussian3(&turn_on, c.accel.turn_on_sigma);
  bg_ = Gaussian3(&turn_on, c.gyro.turn_on_sigma);
  Ma_ = Imperfection(c.accel, &turn_on);
  Mg_ = Imperfection(c.gyro, &turn_on);
  for (double f : c.vibration_hz) {
    tones_.push_back({2 * M_PI * f, vib.Uniform(0, 2 * M_PI), vib.Uniform(0, 2 * M_PI),
                      Gaussian3(&vib, 1).normalized(), Gaussian3(&vib, 1).normalized()});
  }
  const double dt = 1.0 / c.rate_hz;
  wa_ = c.accel.noise_density / std::sqrt(dt), wg_ = c.gyro.noise_density / std::sqrt(dt);
  rwa_ = c.accel.random_walk * std::sqrt(dt), rwg_ = c.gyro.random_walk * std::sqrt(dt);
}

msgs::ImuSample ImuSimulator::Sample(const BodyState& s, ImuTruth* truth, bool* clipped) {
  ImuTruth tr{s.t_ns, SpecificForce(s), s.omega_body, ba_, bg_};
  Eigen::Vector3d vib_a = Eigen::Vector3d::Zero(), vib_g = Eigen::Vector3d::Zero();
  const double ts = msgs::NsToSeconds(s.t_ns);
  for (const Tone& tone : tones_) {
    vib_a += tone.dir_a * (config_.vibration_accel_mps2 * std::sin(tone.omega * ts + tone.phase_a));
    vib_g += tone.dir_g * (config_.vibration_gyro_radps * std::sin(tone.omega * ts + tone.phase_g));
  }
  Eigen::Vector3d a = Ma_ * (tr.specific_force + vib_a) + ba_ + Gaussian3(&noise_, wa_);
  Eigen::Vector3d g = Mg_ * (tr.angular_rate + vib_g) + bg_ + Gaussian3(&noise_, wg_);
  const int clip = Clip(&a, config_.accel.saturation) | Clip(&g, config_.gyro.saturation);
  if (clipped) *clipped = clip != 0;
  if (truth) *truth = tr;
  ba_ += Gaussian3(&noise_, rwa_);  // Kalibr: b[k+1] = b[k] + sigma_b sqrt(dt) n[k]
  bg_ += Gaussian3(&noise_, rwg_);
  return {s.t_ns, a, g};
}

ImuRecord SimulateImu(const Trajectory& truth, const ImuConfig& c, std::uint64_t seed) {
  ImuSimulator imu(c, seed);
  ImuRecord rec;
  if (truth.empty()) return rec;
  const double dt = 1.0 / c.rate_hz;
  const msgs::TimeNs t0 = truth.front().t_ns, t_end = truth.back().t_ns;
  for (long k = 0;; ++k) {
    const msgs::TimeNs t = t0 + msgs::SecondsToNs(k * dt);
    if (t > t_end) break;
    ImuTruth tr;
    bool clipped = false;
    rec.samples.push_back(imu.Sample(Interpolate(truth, t), &tr, &clipped));
    rec.truth.push_back(tr);
    rec.saturated += clipped;
  }
  return rec;
}

}  // namespace sylva::sim
