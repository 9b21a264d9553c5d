// Sweeps through Slurm job arrays: the array script run task by task (and, opt-in, by a real
// local Slurm), merged, against the same sweep run locally.

#include "eval/study/slurm.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>

#include "eval/config/config_error.hpp"
#include "eval/study/results_db.hpp"
#include "tests/eval/study/runner_folder.hpp"

namespace sylva::eval {
namespace {

using testing::Folder;

// The runs' metrics by id, without the wall times (which differ between runs of the same run).
std::map<std::string, std::map<std::string, double>> MetricsById(
    const std::vector<RunRecord>& recs) {
  std::map<std::string, std::map<std::string, double>> out;
  for (const auto& r : recs) {
    auto m = r.metrics;
    for (auto it = m.begin(); it != m.end();) {
      const bool timing = it->first == "wall_s" || it->first.find("latency") != std::string::npos ||
                          it->first.find("realtime") != std::string::npos ||
                          it->first == "peak_rss_mb" || it->first == "throughput";
      it = timing ? m.erase(it) : std::next(it);
    }
    out[r.id] = m;
  }
  return out;
}

int Shell(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Runs the sweep's Slurm array script with `submit` (each task, or sbatch), merges, and compares
// with the same sweep run locally.
void CheckSlurmAgainstLocal(
    const Folder& f, const std::function<void(const std::string& script, int tasks)>& submit) {
  const Sweep sweep =
      f.Load("axes:\n  - {key: sim.lidar.range_sigma_m, values: [0.01, 0.03]}\nseeds: 2\n");
  const std::string slurm_out = (f.dir / "slurm_out").string();
  const std::string script = WriteSlurmScript(sweep, (f.dir / "sweep.yaml").string(), slurm_out,
                                              SYLVA_CLI, SlurmOptions{});
  std::ifstream in(script);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("#SBATCH --array=0-1\n"), std::string::npos) << text;
  EXPECT_NE(text.find("--task \"$SLURM_ARRAY_TASK_ID\""), std::string::npos) << text;
  submit(script, GridPoints(sweep));
  const SweepOutcome merged = MergeRecords(slurm_out);
  EXPECT_EQ(merged.ok, 4);
  EXPECT_EQ(merged.failed, 0);

  RunSweep(sweep, f.Options(2));
  const auto local = ResultsDb(f.Options(2).out + "/results.sqlite").Records();
  const auto remote = ResultsDb(slurm_out + "/results.sqlite").Records();
  ASSERT_EQ(remote.size(), 4u);
  EXPECT_EQ(MetricsById(remote), MetricsById(local));  // same runs, bit-identical metrics
  // Merging again duplicates nothing.
  MergeRecords(slurm_out);
  EXPECT_EQ(ResultsDb(slurm_out + "/results.sqlite").Records().size(), 4u);
  // Records of this sweep are not taken for another one's (another set).
  EXPECT_THROW(RunSlurmTask(f.Load("set: {duration_s: 2}\naxes:\n  - {key: "
                                   "sim.lidar.range_sigma_m, values: [0.01, 0.03]}\nseeds: 2\n"),
                            slurm_out, 0, SYLVA_CLI),
               ConfigError);
}

TEST(Slurm, ArrayTasksAndMergeMatchALocalRun) {
  Folder f;
  // The array script as Slurm would run it, task by task (SLURM_ARRAY_TASK_ID set).
  CheckSlurmAgainstLocal(f, [](const std::string& script, int tasks) {
    for (int t = 0; t < tasks; ++t)
      ASSERT_EQ(
          Shell("SLURM_ARRAY_TASK_ID=" + std::to_string(t) + " bash '" + script + "' 2>/dev/null"),
          0);
  });
}

// Opt-in: a real single-node Slurm (bash scripts/slurm_local.sh start; export SLURM_CONF=...;
// SYLVA_SLURM_TEST=1).
TEST(Slurm, ArrayOnARealLocalSlurm) {
  const char* opt_in = std::getenv("SYLVA_SLURM_TEST");
  if (!opt_in || std::string(opt_in) != "1")
    GTEST_SKIP() << "set SYLVA_SLURM_TEST=1 with a running Slurm (scripts/slurm_local.sh)";
  Folder f;
  CheckSlurmAgainstLocal(f, [](const std::string& script, int) {
    ASSERT_EQ(Shell("sbatch --wait --quiet '" + script + "'"), 0);
  });
}

}  // namespace
}  // namespace sylva::eval
