// Scene generation: scenes::GenerateForest for the default stand (mixed_broadleaf) at 1 ha and
// 4 ha, and for every built-in stand type at 1 ha. Counters: parts/objects/trees of the forest
// and the time per part (equal at 1 ha and 4 ha when generation scales linearly with area).

#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>
#include <vector>

#include "bench/bench_support.hpp"
#include "scenes/generator.hpp"
#include "scenes/stand.hpp"

namespace sylva::bench {
namespace {

constexpr std::uint64_t kSeed = 1;  // the default scenario's seed

void BenchGenerateForest(benchmark::State& state, const std::string& stand, double side_m) {
  const scenes::StandConfig config = scenes::StandPreset(stand);
  std::size_t parts = 0, objects = 0, trees = 0;
  for (auto _ : state) {
    scenes::Forest forest = scenes::GenerateForest(config, side_m, side_m, kSeed);
    parts = forest.PartCount(), objects = forest.objects.size(), trees = forest.trees.size();
    benchmark::DoNotOptimize(forest);
  }
  state.counters["parts"] = static_cast<double>(parts);
  state.counters["objects"] = static_cast<double>(objects);
  state.counters["trees"] = static_cast<double>(trees);
  // Seconds per part: kIsIterationInvariantRate multiplies by iterations, kInvert turns the rate
  // (parts per second) into time per part.
  state.counters["s_per_part"] =
      benchmark::Counter(static_cast<double>(parts), benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}

std::string Name(const std::string& stand, double side_m) {
  return "GenerateForest/" + stand + "/" + HectareName(side_m);
}

}  // namespace
}  // namespace sylva::bench

int main(int argc, char** argv) {
  using sylva::bench::Name;
  const std::string kDefault = "mixed_broadleaf";
  std::vector<sylva::bench::Ratio> ratios;
  for (double side_m : {100.0, 200.0}) {
    benchmark::RegisterBenchmark(Name(kDefault, side_m).c_str(), sylva::bench::BenchGenerateForest,
                                 kDefault, side_m)
        ->Unit(benchmark::kMillisecond);
  }
  ratios.push_back({"4 ha / 1 ha generation time (4 = linear in area)", Name(kDefault, 200),
                    Name(kDefault, 100)});
  ratios.push_back({"4 ha / 1 ha time per part (1 = linear in parts)", Name(kDefault, 200),
                    Name(kDefault, 100), "s_per_part"});
  for (const std::string& stand : sylva::scenes::StandTypes()) {
    if (stand == kDefault) {
      continue;  // registered above
    }
    benchmark::RegisterBenchmark(Name(stand, 100).c_str(), sylva::bench::BenchGenerateForest, stand,
                                 100.0)
        ->Unit(benchmark::kMillisecond);
    std::string label = stand;
    label.append(" / ").append(kDefault).append(" at 1 ha");
    ratios.push_back({label, Name(stand, 100), Name(kDefault, 100)});
  }
  return sylva::bench::RunWithRatios(argc, argv, std::move(ratios));
}
