#pragma once
// Shared pieces of the benchmarks: the default forest at a given size, and a console reporter
// that ends the table with ratios between named runs (STYLE.md: benchmarks print ratios).

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "eval/drive/run.hpp"
#include "eval/scenario/scenario.hpp"
#include "scenes/forest.hpp"
#include "sim/world/world.hpp"

namespace sylva::bench {

// The default scenario's forest (mixed_broadleaf, seed 1) on a square of `side_m` x `side_m`.
inline scenes::Forest DefaultForest(double side_m) {
  eval::Scenario scenario = eval::DefaultScenario();
  scenario.scene.size_m = {side_m, side_m};
  return eval::MakeForest(scenario);
}

// DefaultForest(side_m), generated once per process and shared (thread-safe).
inline const scenes::Forest& SharedForest(double side_m) {
  static std::mutex mutex;
  static std::map<double, std::unique_ptr<const scenes::Forest>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[side_m];
  if (!slot) {
    slot = std::make_unique<const scenes::Forest>(DefaultForest(side_m));
  }
  return *slot;
}

// A world on SharedForest(side_m) without the MuJoCo render model (what rays and flights need),
// built once per process and shared (thread-safe; World is immutable).
inline const sim::World& SharedWorld(double side_m) {
  static std::mutex mutex;
  static std::map<double, std::unique_ptr<const sim::World>> cache;
  const scenes::Forest& forest = SharedForest(side_m);
  const std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[side_m];
  if (!slot) {
    sim::WorldConfig config;
    config.build_render_model = false;
    slot = std::make_unique<const sim::World>(forest, config);
  }
  return *slot;
}

// "1ha", "4ha": the names used for forests of 100 m and 200 m side.
inline std::string HectareName(double side_m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%gha", side_m * side_m / 1e4);
  return buf;
}

// One ratio to print: numerator run / denominator run, both named by their full benchmark name
// (as printed in the table). `metric` is "time" (per iteration, as the table reports it: wall
// clock with UseRealTime, else CPU), "real_time", "cpu_time", or a counter name.
// With an empty `denominator`, the numerator's metric is divided by `divisor` instead (a target).
struct Ratio {
  std::string label;
  std::string numerator, denominator;
  std::string metric = "time";
  double divisor = 1;
};

// The usual console table, then one line per ratio whose two runs both ran (a --benchmark_filter
// may leave some out). Other output formats: use --benchmark_out=FILE --benchmark_out_format=json.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  // Tabular counters; colour only on a terminal.
  explicit RatioReporter(std::vector<Ratio> ratios)
      : ConsoleReporter(isatty(STDOUT_FILENO) ? OO_ColorTabular : OO_Tabular),
        ratios_(std::move(ratios)) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.error_occurred) {
        continue;
      }
      std::map<std::string, double> metrics;
      const double iterations = run.iterations > 0 ? static_cast<double>(run.iterations) : 1.0;
      // "time": the time the benchmark reports (and its rate counters use): wall-clock with
      // UseRealTime, CPU time otherwise.
      const double real_s = run.real_accumulated_time / iterations,
                   cpu_s = run.cpu_accumulated_time / iterations;
      metrics["time"] = run.run_name.time_type.empty() ? cpu_s : real_s;
      metrics["real_time"] = real_s;
      metrics["cpu_time"] = cpu_s;
      for (const auto& [name, counter] : run.counters) {
        metrics[name] = counter.value;
      }
      results_[run.benchmark_name()] = std::move(metrics);
    }
    ConsoleReporter::ReportRuns(runs);
  }

  void Finalize() override {
    std::ostream& out = GetOutputStream();
    bool header = false;
    for (const Ratio& r : ratios_) {
      const double* num = Find(r.numerator, r.metric);
      const double* den = r.denominator.empty() ? &r.divisor : Find(r.denominator, r.metric);
      if (!num || !den || *den == 0) {
        continue;
      }
      if (!header) {
        out << "\nRatios\n";
        header = true;
      }
      char line[512];
      std::snprintf(line, sizeof line, "  %-72s %8.3f  (%s)\n", r.label.c_str(), *num / *den,
                    r.metric.c_str());
      out << line;
    }
    ConsoleReporter::Finalize();
  }

 private:
  const double* Find(const std::string& run, const std::string& metric) const {
    const auto it = results_.find(run);
    if (it == results_.end()) {
      return nullptr;
    }
    const auto m = it->second.find(metric);
    return m == it->second.end() ? nullptr : &m->second;
  }

  std::vector<Ratio> ratios_;
  std::map<std::string, std::map<std::string, double>> results_;
};

// Initialize, run the registered benchmarks with a RatioReporter, shut down: the end of every
// bench main().
inline int RunWithRatios(int argc, char** argv, std::vector<Ratio> ratios) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
    return 1;
  }
  RatioReporter reporter(std::move(ratios));
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}

}  // namespace sylva::bench
