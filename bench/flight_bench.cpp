// Flight simulation speed: sim::Fly (1 kHz MuJoCo physics, controller, ground truth, proximity
// monitor through Embree every 10 steps) along the default lawn-mower reference (sim::PlanFlight
// with the default FlightPlanConfig) over the default forest at 1 ha and at 4 ha, the first
// 60 s of flight. The physics model holds the UAV alone, so the step cost should not grow with
// the forest: the 4 ha / 1 ha ratio of the real-time factor should be close to 1.
// Counters: realtime_factor (simulated seconds per wall second), us_per_step.

#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <vector>

#include "bench/bench_support.hpp"
#include "sim/flight/flight.hpp"
#include "sim/flight/flight_plan.hpp"
#include "sim/world/world.hpp"

namespace sylva::bench {
namespace {

constexpr double kSides_m[] = {100, 200};  // 1 ha and 4 ha
constexpr double kMaxDuration_s = 60;

// The default plan over SharedWorld(side_m), planned once (Google Benchmark calls BenchFly several
// times while it picks the iteration count).
const sim::ReferenceTrajectory& SharedReference(double side_m) {
  static std::map<double, sim::ReferenceTrajectory> cache;
  auto it = cache.find(side_m);
  if (it == cache.end()) {
    it = cache.emplace(side_m, sim::PlanFlight(SharedWorld(side_m), sim::FlightPlanConfig{})).first;
  }
  return it->second;
}

void BenchFly(benchmark::State& state, double side_m) {
  const sim::World& world = SharedWorld(side_m);
  const sim::ReferenceTrajectory& reference = SharedReference(side_m);
  sim::FlightConfig config;
  config.max_duration_s = kMaxDuration_s;
  double sim_s = 0, wall_s = 0, steps = 0, faults = 0;
  for (auto _ : state) {
    const sim::FlightResult flight = sim::Fly(world, reference, config);
    sim_s += flight.stats.sim_seconds;
    wall_s += flight.stats.wall_seconds;  // Fly's own clock: the whole call, set-up included
    steps += static_cast<double>(flight.stats.steps);
    faults =
        static_cast<double>(flight.stats.proximity_violations + flight.stats.non_finite_states);
  }
  if (wall_s <= 0 || steps <= 0) {
    return;
  }
  state.counters["realtime_factor"] = sim_s / wall_s;
  state.counters["us_per_step"] = wall_s * 1e6 / steps;
  state.counters["steps"] = steps / static_cast<double>(state.iterations());
  state.counters["faults"] = faults;  // proximity violations + non-finite states; expect 0
}

std::string Name(double side_m) { return "Fly/lawnmower_60s/" + HectareName(side_m); }

}  // namespace
}  // namespace sylva::bench

int main(int argc, char** argv) {
  namespace sb = sylva::bench;
  for (double side_m : sb::kSides_m) {
    benchmark::RegisterBenchmark(sb::Name(side_m).c_str(), sb::BenchFly, side_m)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  const std::string one = sb::Name(100) + "/real_time", four = sb::Name(200) + "/real_time";
  std::vector<sb::Ratio> ratios = {
      {"Real-time factor 4 ha / 1 ha (1 = step cost independent of the forest)", four, one,
       "realtime_factor"},
      {"Time per step 4 ha / 1 ha", four, one, "us_per_step"},
  };
  return sb::RunWithRatios(argc, argv, std::move(ratios));
}
