// The sweep runner's own cost per run: a sweep of short real `sylva run` children (a 1 s flight
// over a 40 m forest, the stack on), timed whole and against the children's own wall time.
//   overhead_s_per_run = (sweep wall - children's wall / jobs) / runs
// which holds what the runner adds: clearing folders, starting processes, reading metrics,
// one committed transaction per run, the curves at the end.

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "bench/bench_support.hpp"
#include "eval/study/sweep.hpp"
#include "eval/study/sweep_runner.hpp"

namespace sylva::bench {
namespace {

namespace fs = std::filesystem;

void BenchRunner(benchmark::State& state) {
  const int runs = static_cast<int>(state.range(0)), jobs = static_cast<int>(state.range(1));
  const fs::path dir =
      fs::temp_directory_path() / ("sylva_sweep_bench_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "tiny.yaml") << "name: tiny\nscene: {size_m: [40, 40]}\nduration_s: 1\n";
  std::string values;
  for (int k = 0; k < runs; ++k) values += (k ? ", " : "") + std::to_string(0.01 + 0.001 * k);
  std::ofstream(dir / "sweep.yaml")
      << "name: bench\nbase: tiny.yaml\naxes:\n  - {key: sim.lidar.range_sigma_m, values: ["
      << values << "]}\n";
  const eval::Sweep sweep = eval::LoadSweep((dir / "sweep.yaml").string());
  eval::SweepOutcome o;
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(dir / "out");
    state.ResumeTiming();
    eval::SweepOptions opt;
    opt.out = (dir / "out").string();
    opt.jobs = jobs;
    opt.sylva = SYLVA_CLI;
    opt.log = nullptr;
    o = eval::RunSweep(sweep, opt);
  }
  state.counters["runs"] = o.ok + o.failed;
  state.counters["failed"] = o.failed;
  state.counters["run_s"] = o.run_wall_s / runs;
  state.counters["overhead_s_per_run"] = (o.wall_s - o.run_wall_s / jobs) / runs;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sylva::bench

int main(int argc, char** argv) {
  namespace sb = sylva::bench;
  benchmark::RegisterBenchmark("Runner/runs_jobs", sb::BenchRunner)
      ->Args({10, 1})
      ->Unit(benchmark::kSecond)
      ->Iterations(1)
      ->UseRealTime();
  benchmark::RegisterBenchmark("Runner/runs_jobs", sb::BenchRunner)
      ->Args({10, 2})
      ->Unit(benchmark::kSecond)
      ->Iterations(1)
      ->UseRealTime();
  return sb::RunWithRatios(
      argc, argv,
      {{"Runner overhead per run, 1 job / 1 s target",
        "Runner/runs_jobs/10/1/iterations:1/real_time", "", "overhead_s_per_run", 1},
       {"Runner overhead per run, 2 jobs / 1 s target",
        "Runner/runs_jobs/10/2/iterations:1/real_time", "", "overhead_s_per_run", 1}});
}
