#include "sim/sensors/clock.hpp"

#include <cmath>

namespace sylva::sim {

std::string ClockConfig::Validate() const {
  if (!(std::abs(offset_s) <= 3600)) return "offset_s: must be within +-3600 s";
  if (!(std::abs(drift_ppm) <= 1000)) return "drift_ppm: must be within +-1000 ppm";
  if (!(jitter_s >= 0 && jitter_s <= 1)) return "jitter_s: must be in [0, 1] s";
  for (const auto& [t, jump] : steps) {
    if (!(t >= 0 && std::abs(jump) <= 3600))
      return "steps: each is [true time >= 0, jump within +-3600 s]";
  }
  return {};
}

DeviceClock::DeviceClock(const ClockConfig& config, std::uint64_t seed, const std::string& device)
    : config_(config), rng_(seed, "sim.clock." + device), device_(device) {}

msgs::TimeNs DeviceClock::Read(msgs::TimeNs t_ns) const {
  const double t = msgs::NsToSeconds(t_ns);
  double error = config_.offset_s + config_.drift_ppm * 1e-6 * t;
  for (const auto& [at, jump] : config_.steps) {
    if (t >= at) error += jump;
  }
  return t_ns + msgs::SecondsToNs(error);
}

msgs::TimeNs DeviceClock::Stamp(msgs::TimeNs t_ns) {
  const double jitter = config_.jitter_s > 0 ? rng_.Normal(0, config_.jitter_s) : 0.0;
  return Read(t_ns) + msgs::SecondsToNs(jitter);
}

}  // namespace sylva::sim
