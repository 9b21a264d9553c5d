#pragma once
// The payload's LiDAR and IMU as their devices send them: simulated from the flown truth,
// perturbed inside the scenario's windows, stamped in each device's clock. Shared by
// `sylva export` (which writes them) and `sylva run` (which feeds them to the stack).

#include <vector>

#include "eval/scenario.hpp"
#include "sim/clock.hpp"
#include "sim/gnss.hpp"
#include "sim/lidar.hpp"
#include "sim/perturbation.hpp"
#include "sim/world.hpp"

namespace sylva::eval {

struct PayloadScan {
  sim::LidarFrame frame;  // frame.scan.stamp_ns: the LiDAR clock's stamp; truth in frame.truth
  bool dropped = false;   // silenced by a dropout: the sensor sent nothing
};

class PayloadLidar {
 public:
  PayloadLidar(const Scenario& scenario, const sim::World& world, const sim::Trajectory& truth);
  int scan_count() const { return count_; }
  // Scans [first, first + n) made on `threads` threads, returned in order; identical for any
  // thread count (call in increasing order: the clock's jitter is a stream).
  std::vector<PayloadScan> Make(int first, int n, int threads);
  const sim::PerturbationStats& stats() const { return stats_; }

 private:
  const Scenario& s_;
  const sim::Trajectory& truth_;
  sim::LidarSimulator lidar_;
  std::vector<sim::AgentSet> agents_;
  sim::DeviceClock clock_;
  sim::PerturbationStats stats_;
  int count_ = 0;
};

// The IMU's samples, perturbed and stamped in the IMU clock; adds to `stats`.
std::vector<msgs::ImuSample> PayloadImu(const Scenario& scenario, const sim::Trajectory& truth, sim::PerturbationStats* stats);

// The receiver's fixes (from sim::SimulateGnss, true times) stamped in the GNSS clock, as the
// receiver sends them.
std::vector<msgs::GnssFix> PayloadGnssFixes(const Scenario& scenario, const sim::GnssRecord& record);

}  // namespace sylva::eval
