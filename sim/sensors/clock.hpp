#pragma once
// Device clocks: each device of the payload (LiDAR, IMU, GNSS receiver, cameras) and both
// onboard computers (Jetson, NUC) stamps in its own clock: true time plus an offset, a drift
// (ppm), optional steps (a time jump at a true time, as when chrony steps a clock) and white
// jitter on every stamp. Truth keeps true times.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "random/rng.hpp"
#include "system/msgs/time.hpp"

namespace sylva::sim {

struct ClockConfig {
  double offset_s = 0;                           // at true time 0
  double drift_ppm = 0;                          // rate error
  double jitter_s = 0;                           // per stamp, 1 sigma
  std::vector<std::pair<double, double>> steps;  // (true time s, jump s), applied from then on
  std::string Validate() const;                  // empty when valid
};

class DeviceClock {
 public:
  DeviceClock(const ClockConfig& config, std::uint64_t seed, const std::string& device);
  // The device's reading of true time `t_ns`, without jitter (monotone unless a step is negative).
  msgs::TimeNs Read(msgs::TimeNs t_ns) const;
  // A stamp: Read plus this stamp's jitter (draws from the clock's own stream).
  msgs::TimeNs Stamp(msgs::TimeNs t_ns);
  const std::string& device() const { return device_; }

 private:
  ClockConfig config_;
  random::Rng rng_;
  std::string device_;
};

}  // namespace sylva::sim
