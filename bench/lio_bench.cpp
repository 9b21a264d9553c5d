// The LiDAR-inertial front end's per-scan latency (issue 4's speed target: median <= 20 ms,
// p95 <= 40 ms on one thread for front end + back end). The first 30 s of the under-canopy loop
// scenario (its forest, flight, LiDAR, IMU and clocks) are simulated once, outside the timing;
// each iteration then runs lio::LidarInertialOdometry over all of it, scan by scan, on one
// thread. Counters: latency_ms_median, latency_ms_p95, latency_ms_max, scans_per_s,
// realtime_factor (scan time per processing time).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>

#include "bench/bench_support.hpp"
#include "eval/payload.hpp"
#include "eval/run.hpp"
#include "sim/flight.hpp"
#include "system/lio/odometry.hpp"

namespace sylva::bench {
namespace {

struct Recording {
  std::vector<msgs::LidarScan> scans;
  std::vector<msgs::ImuSample> imu;
  Eigen::Isometry3d T_body_lidar;
};

const Recording& UnderCanopy() {
  static const Recording rec = [] {
    const eval::Scenario s =
        eval::LoadScenario(std::string(SYLVA_SOURCE_DIR) + "/scenes/scenarios/under_canopy_loop.yaml", {"duration_s=30"});
    const sim::World world(eval::MakeForest(s), eval::WorldConfigFor(s, false));
    const sim::FlightResult flight = sim::Fly(world, sim::PlanFlight(world, s.flight), eval::FlightConfigFor(s));
    Recording r;
    eval::PayloadLidar lidar(s, world, flight.truth);
    for (const eval::PayloadScan& p : lidar.Make(0, lidar.scan_count(), 2)) {
      if (!p.dropped) r.scans.push_back(p.frame.scan);
    }
    sim::PerturbationStats stats;
    r.imu = eval::PayloadImu(s, flight.truth, &stats);
    r.T_body_lidar = s.sensors.lidar.T_body_lidar;
    return r;
  }();
  return rec;
}

void BenchFrontEnd(benchmark::State& state) {
  const Recording& rec = UnderCanopy();
  std::vector<double> latency;
  double busy = 0;
  for (auto _ : state) {
    lio::LidarInertialOdometry lio(rec.T_body_lidar);
    std::size_t next = 0;
    latency.clear();
    busy = 0;
    for (const msgs::LidarScan& scan : rec.scans) {
      const auto t0 = std::chrono::steady_clock::now();
      while (next < rec.imu.size() && rec.imu[next].stamp_ns <= scan.stamp_ns + 100'000'000) lio.AddImu(rec.imu[next++]);
      benchmark::DoNotOptimize(lio.AddScan(scan));
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      latency.push_back(ms);
      busy += ms;
    }
  }
  std::sort(latency.begin(), latency.end());
  const auto at = [&](double q) { return latency[static_cast<std::size_t>(q * (latency.size() - 1))]; };
  state.counters["latency_ms_median"] = at(0.5);
  state.counters["latency_ms_p95"] = at(0.95);
  state.counters["latency_ms_max"] = latency.back();
  state.counters["scans_per_s"] = 1000.0 * latency.size() / busy;
  state.counters["realtime_factor"] = 100.0 * latency.size() / busy;  // 0.1 s of scan each
}

}  // namespace
}  // namespace sylva::bench

int main(int argc, char** argv) {
  namespace sb = sylva::bench;
  benchmark::RegisterBenchmark("FrontEnd/under_canopy_loop_30s", sb::BenchFrontEnd)->Unit(benchmark::kSecond)->Iterations(1);
  return sb::RunWithRatios(argc, argv, {{"Median latency / 20 ms target", "FrontEnd/under_canopy_loop_30s/iterations:1", "", "latency_ms_median", 20},
                                         {"p95 latency / 40 ms target", "FrontEnd/under_canopy_loop_30s/iterations:1", "", "latency_ms_p95", 40}});
}
