// Per-scan latency of the SLAM stack (issue 4's speed target: median <= 20 ms, p95 <= 40 ms on
// one thread for front end + back end). A scenario's first seconds (forest, flight, LiDAR, IMU,
// GNSS, clocks) are simulated once, outside the timing; each iteration then runs the stack over
// all of it, message by message, on one thread:
//   FrontEnd/...  lio::LidarInertialOdometry alone
//   Stack/...     graph::LioSam: front end + Ceres back end (window, loop closure, GPS)
// Counters: latency_ms_median, latency_ms_p95, latency_ms_max, scans_per_s, realtime_factor
// (scan time per processing time).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>

#include "bench/bench_support.hpp"
#include "eval/drive/run.hpp"
#include "sim/flight/flight.hpp"
#include "sim/payload/payload.hpp"
#include "system/graph/lio_sam.hpp"
#include "system/lio/odometry.hpp"

namespace sylva::bench {
namespace {

struct Recording {
  std::vector<msgs::LidarScan> scans;
  std::vector<msgs::ImuSample> imu;
  std::vector<msgs::GnssFix> gnss;
  Eigen::Isometry3d T_body_lidar;
  graph::StackConfig stack;
};

Recording Record(const std::string& scenario, double seconds) {
  const eval::Scenario s =
      eval::LoadScenario(std::string(SYLVA_SOURCE_DIR) + "/scenarios/" + scenario + ".yaml",
                         {"duration_s=" + std::to_string(seconds)});
  const eval::FlownScenario flown = eval::FlyScenario(s, false);
  Recording r;
  sim::Payload payload(s.sensors, s.perturb, s.seed, *flown.world, flown.flight.truth);
  for (const sim::PayloadScan& p : payload.Scans(0, payload.scan_count(), 2)) {
    if (!p.dropped) r.scans.push_back(p.frame.scan);
  }
  r.imu = payload.Imu();
  if (s.system.stack.back_end.gps.enabled) r.gnss = payload.GnssFixes();
  r.T_body_lidar = s.sensors.lidar.T_body_lidar;
  r.stack = s.system.stack;
  return r;
}

const Recording& UnderCanopy() {
  static const Recording rec = Record("under_canopy_loop", 30);
  return rec;
}

const Recording& OverCanopy() {
  static const Recording rec = Record("over_canopy_lawnmower", 60);
  return rec;
}

void Report(benchmark::State& state, std::vector<double> latency, double busy) {
  std::sort(latency.begin(), latency.end());
  const auto at = [&](double q) {
    return latency[static_cast<std::size_t>(q * (latency.size() - 1))];
  };
  state.counters["latency_ms_median"] = at(0.5);
  state.counters["latency_ms_p95"] = at(0.95);
  state.counters["latency_ms_max"] = latency.back();
  state.counters["scans_per_s"] = 1000.0 * latency.size() / busy;
  state.counters["realtime_factor"] = 100.0 * latency.size() / busy;  // 0.1 s of scan each
}

void BenchStack(benchmark::State& state, const Recording& rec) {
  std::vector<double> latency;
  double busy = 0;
  for (auto _ : state) {
    graph::LioSam stack(rec.T_body_lidar, rec.stack);
    std::size_t next = 0, next_gnss = 0;
    latency.clear();
    busy = 0;
    for (const msgs::LidarScan& scan : rec.scans) {
      const auto t0 = std::chrono::steady_clock::now();
      const msgs::TimeNs end = scan.stamp_ns + 100'000'000;
      while (next < rec.imu.size() && rec.imu[next].stamp_ns <= end) stack.AddImu(rec.imu[next++]);
      while (next_gnss < rec.gnss.size() && rec.gnss[next_gnss].stamp_ns <= end)
        stack.AddGnss(rec.gnss[next_gnss++]);
      benchmark::DoNotOptimize(stack.AddScan(scan));
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      latency.push_back(ms);
      busy += ms;
    }
  }
  Report(state, latency, busy);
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
      while (next < rec.imu.size() && rec.imu[next].stamp_ns <= scan.stamp_ns + 100'000'000)
        lio.AddImu(rec.imu[next++]);
      benchmark::DoNotOptimize(lio.AddScan(scan));
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      latency.push_back(ms);
      busy += ms;
    }
  }
  Report(state, latency, busy);
}

}  // namespace
}  // namespace sylva::bench

int main(int argc, char** argv) {
  namespace sb = sylva::bench;
  benchmark::RegisterBenchmark("FrontEnd/under_canopy_loop_30s", sb::BenchFrontEnd)
      ->Unit(benchmark::kSecond)
      ->Iterations(1);
  benchmark::RegisterBenchmark("Stack/under_canopy_loop_30s",
                               [](benchmark::State& s) { sb::BenchStack(s, sb::UnderCanopy()); })
      ->Unit(benchmark::kSecond)
      ->Iterations(1);
  benchmark::RegisterBenchmark("Stack/over_canopy_lawnmower_60s",
                               [](benchmark::State& s) { sb::BenchStack(s, sb::OverCanopy()); })
      ->Unit(benchmark::kSecond)
      ->Iterations(1);
  const char* under = "Stack/under_canopy_loop_30s/iterations:1";
  const char* over = "Stack/over_canopy_lawnmower_60s/iterations:1";
  return sb::RunWithRatios(
      argc, argv,
      {{"Stack median latency under canopy / 20 ms target", under, "", "latency_ms_median", 20},
       {"Stack p95 latency under canopy / 40 ms target", under, "", "latency_ms_p95", 40},
       {"Stack median latency over canopy / 20 ms target", over, "", "latency_ms_median", 20},
       {"Stack p95 latency over canopy / 40 ms target", over, "", "latency_ms_p95", 40},
       {"Stack / front end median latency", under, "FrontEnd/under_canopy_loop_30s/iterations:1",
        "latency_ms_median", 1}});
}
