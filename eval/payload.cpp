#include "eval/payload.hpp"

#include <algorithm>
#include <atomic>
#include <thread>

#include "sim/imu.hpp"

namespace sylva::eval {

PayloadLidar::PayloadLidar(const Scenario& s, const sim::World& world, const sim::Trajectory& truth)
    : s_(s),
      truth_(truth),
      lidar_(world, s.sensors.lidar, s.seed),
      agents_(sim::MakeAgents(s.perturb, world.forest(), s.seed)),
      clock_(s.sensors.lidar_clock, s.seed, "lidar"),
      count_(lidar_.ScanCount(truth)) {}

std::vector<PayloadScan> PayloadLidar::Make(int first, int n, int threads) {
  n = std::max(0, std::min(n, count_ - first));
  std::vector<PayloadScan> out(n);
  std::atomic<int> next{0};
  auto work = [&] {
    for (int k; (k = next++) < n;) out[k].frame = lidar_.Scan(truth_, first + k, &agents_);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min(threads, n); ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  for (int k = 0; k < n; ++k) {
    sim::LidarFrame& f = out[k].frame;
    sim::PerturbLidar(s_.perturb, s_.sensors.lidar, s_.seed, first + k, &f, &out[k].dropped, &stats_);
    if (out[k].dropped) continue;
    f.scan.stamp_ns = clock_.Stamp(f.true_stamp_ns) + sim::ClockPerturbation(s_.perturb, "lidar", f.true_stamp_ns);
  }
  return out;
}

std::vector<msgs::ImuSample> PayloadImu(const Scenario& s, const sim::Trajectory& truth, sim::PerturbationStats* stats) {
  sim::ImuRecord imu = sim::SimulateImu(truth, s.sensors.imu, s.seed);
  sim::PerturbImu(s.perturb, s.sensors.imu, s.seed, &imu, stats);
  sim::DeviceClock clock(s.sensors.imu_clock, s.seed, "imu");
  std::vector<msgs::ImuSample> out = imu.samples;
  for (msgs::ImuSample& m : out) m.stamp_ns = clock.Stamp(m.stamp_ns) + sim::ClockPerturbation(s.perturb, "imu", m.stamp_ns);
  return out;
}

std::vector<msgs::GnssFix> PayloadGnssFixes(const Scenario& s, const sim::GnssRecord& record) {
  sim::DeviceClock clock(s.sensors.gnss_clock, s.seed, "gnss");
  std::vector<msgs::GnssFix> out = record.fixes;
  for (msgs::GnssFix& f : out) f.stamp_ns = clock.Stamp(f.stamp_ns) + sim::ClockPerturbation(s.perturb, "gnss", f.stamp_ns);
  return out;
}

}  // namespace sylva::eval
