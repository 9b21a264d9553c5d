// VLP-32C simulation speed: sim::LidarSimulator::Scan (every firing cast from its own pose,
// noise, intensity, dropout) along the default over-canopy lawn-mower (the body frame is the
// payload's, pitched 30 deg)
// and along the default under-canopy loop, on the default 1 ha forest; single and dual return.
// Target (issue 3): one VLP-32C at 10 Hz at least 10x faster than real time on one thread, i.e.
// 100 scans/s. Counters: scans_per_s, realtime_factor (scans/s / 10 Hz), rays_per_s; each
// iteration simulates every scan of the plan's first 20 s.

#include <benchmark/benchmark.h>

#include <map>
#include <string>

#include "bench/bench_support.hpp"
#include "sim/flight/flight.hpp"
#include "sim/flight/flight_plan.hpp"
#include "sim/sensors/lidar.hpp"

namespace sylva::bench {
namespace {

// 20 s of the plan flown once per process.
const sim::Trajectory& SharedTruth(const std::string& plan) {
  static std::map<std::string, sim::Trajectory> cache;
  auto it = cache.find(plan);
  if (it == cache.end()) {
    sim::FlightPlanConfig p;
    p.plan = plan;
    const sim::World& w = SharedWorld(100);
    sim::FlightConfig fc;
    fc.max_duration_s = 20;
    it = cache.emplace(plan, sim::Fly(w, sim::PlanFlight(w, p), fc).truth).first;
  }
  return it->second;
}

void BenchScan(benchmark::State& state, const std::string& plan, bool dual) {
  const sim::World& w = SharedWorld(100);
  const sim::Trajectory& truth = SharedTruth(plan);
  sim::LidarConfig c;
  c.dual_return = dual;
  c.T_body_lidar.translation() = Eigen::Vector3d(0, 0, 0.1);  // on top of the pitched payload
  const sim::LidarSimulator lidar(w, c, 1);
  const int scans = lidar.ScanCount(truth);
  long rays = 0, points = 0;
  // One iteration is every scan of the stretch, so that runs of any length time the same scans
  // (they differ: the flight starts with a climb).
  for (auto _ : state) {
    for (int i = 0; i < scans; ++i) {
      const sim::LidarFrame f = lidar.Scan(truth, i);
      rays += f.stats.rays;
      points += static_cast<long>(f.scan.points.size());
      benchmark::DoNotOptimize(f.scan.points.data());
    }
  }
  const double total = static_cast<double>(state.iterations()) * scans;
  state.counters["scans_per_s"] = benchmark::Counter(total, benchmark::Counter::kIsRate);
  state.counters["realtime_factor"] =
      benchmark::Counter(total / c.rotation_hz, benchmark::Counter::kIsRate);
  state.counters["rays_per_s"] =
      benchmark::Counter(static_cast<double>(rays * (dual ? 5 : 1)), benchmark::Counter::kIsRate);
  state.counters["points_per_scan"] = static_cast<double>(points) / total;
}

}  // namespace
}  // namespace sylva::bench

int main(int argc, char** argv) {
  namespace sb = sylva::bench;
  for (const char* plan : {"lawnmower", "loop"}) {
    for (bool dual : {false, true}) {
      const std::string name = std::string("Scan/") + plan + (dual ? "/dual" : "/single");
      benchmark::RegisterBenchmark(name.c_str(), sb::BenchScan, std::string(plan), dual)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  }
  std::vector<sb::Ratio> ratios = {
      {"Single return over the canopy: real-time factor / 10x target",
       "Scan/lawnmower/single/real_time", "", "realtime_factor", 10},
      {"Single return under the canopy: real-time factor / 10x target",
       "Scan/loop/single/real_time", "", "realtime_factor", 10},
      {"Dual / single return time, over the canopy", "Scan/lawnmower/dual/real_time",
       "Scan/lawnmower/single/real_time"},
  };
  return sb::RunWithRatios(argc, argv, std::move(ratios));
}
