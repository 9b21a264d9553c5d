// The runner with real `sylva run` children: resume after SIGKILL, failures recorded, folders
// that belong to another sweep refused.

#include "eval/study/sweep_runner.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <thread>

#include "eval/config/config_error.hpp"
#include "eval/study/results_db.hpp"
#include "tests/eval/study/runner_folder.hpp"
#include "tests/file_helpers.hpp"

namespace sylva::eval {
namespace {

namespace fs = std::filesystem;
using testing::Folder;

// Processes whose command line mentions `needle` (children of a killed runner would).
int ProcessesMentioning(const std::string& needle) {
  int n = 0;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "cmdline", std::ios::binary);
    std::string cmd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (cmd.find(needle) != std::string::npos && std::stoi(name) != getpid()) ++n;
  }
  return n;
}

// RunSweep in a child process (a runner the test can kill); its pid.
pid_t StartRunner(const Sweep& sweep, const SweepOptions& opt) {
  const pid_t pid = fork();
  if (pid == 0) {
    try {
      RunSweep(sweep, opt);
    } catch (...) {
    }
    _exit(0);
  }
  return pid;
}

TEST(SweepRunner, KilledSweepResumesWithoutLossOrDuplicates) {
  Folder f;
  const Sweep sweep =
      f.Load("axes:\n  - {key: sim.lidar.range_sigma_m, values: [0.01, 0.02, 0.03]}\nseeds: 2\n");
  const SweepOptions opt = f.Options(2);
  const std::string db_path = opt.out + "/results.sqlite";

  const pid_t runner = StartRunner(sweep, opt);
  ASSERT_GE(runner, 0);
  // Kill the runner (SIGKILL: no clean-up) once a run is recorded and others are under way.
  std::vector<RunRecord> before;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  bool mid_way = false;
  while (!mid_way && std::chrono::steady_clock::now() < deadline) {
    if (fs::exists(db_path)) {
      before = ResultsDb(db_path).Records();
      mid_way =
          !before.empty() && before.size() < 5u && ProcessesMentioning(opt.out + "/runs/") > 0;
    }
    if (!mid_way) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(mid_way) << "no moment with a run recorded and another running";
  kill(runner, SIGKILL);
  int status = 0;
  waitpid(runner, &status, 0);
  before = ResultsDb(db_path).Records();
  ASSERT_LT(before.size(), 6u) << "the sweep finished before it was killed";
  // Its children die with it.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(ProcessesMentioning(opt.out + "/runs/"), 0);

  const SweepOutcome o = RunSweep(sweep, opt);
  EXPECT_EQ(o.total, 6);
  EXPECT_EQ(o.skipped, static_cast<int>(before.size()));
  EXPECT_EQ(o.ok, 6 - static_cast<int>(before.size()));
  EXPECT_EQ(o.failed, 0);
  const auto after = ResultsDb(db_path).Records();
  ASSERT_EQ(after.size(), 6u);
  std::set<std::string> ids;
  for (const auto& r : after) {
    ids.insert(r.id);
    EXPECT_EQ(r.status, "ok") << r.reason;
    EXPECT_TRUE(r.metrics.count("ate_rmse_m")) << r.id;
    EXPECT_TRUE(fs::exists(fs::path(opt.out) / r.folder / "metrics.json"));
  }
  EXPECT_EQ(ids.size(), 6u);
  // What was finished before the kill is untouched.
  for (const auto& b : before) {
    const auto it =
        std::find_if(after.begin(), after.end(), [&](const RunRecord& a) { return a.id == b.id; });
    ASSERT_NE(it, after.end());
    EXPECT_EQ(it->finished_utc, b.finished_utc);
    EXPECT_EQ(it->metrics, b.metrics);
  }
  // A third time: nothing to run.
  const SweepOutcome again = RunSweep(sweep, opt);
  EXPECT_EQ(again.skipped, 6);
  EXPECT_EQ(again.ok + again.failed, 0);
}

TEST(SweepRunner, FailedRunIsRecordedWithItsReasonAndTheSweepGoesOn) {
  Folder f;
  // The second step asks for a flight the planner refuses at run time (0.5 m above ground).
  const Sweep sweep = f.Load(
      "axes:\n"
      "  - name: plan\n"
      "    zip:\n"
      "      flight.plan: [lawnmower, waypoints, lawnmower]\n"
      "      flight.waypoints.points: ['[[0,0,10],[10,0,10]]', '[[0,0,0.5],[10,0,0.5]]', "
      "'[[0,0,10],[10,0,10]]']\n"
      "      system.enabled: [true, true, false]\n"
      "    labels: [good, refused, no_stack]\n");
  const SweepOutcome o = RunSweep(sweep, f.Options(1));
  EXPECT_EQ(o.ok, 1);
  EXPECT_EQ(o.failed, 2);
  const auto recs = ResultsDb(f.Options(1).out + "/results.sqlite").Records();
  ASSERT_EQ(recs.size(), 3u);
  for (const auto& r : recs) {
    if (r.params[0].second == "no_stack") {  // exits 0 with nothing to score
      EXPECT_EQ(r.status, "failed");
      EXPECT_EQ(r.exit_code, 0);
      EXPECT_NE(r.reason.find("no metrics.json"), std::string::npos) << r.reason;
      EXPECT_EQ(r.metrics.at("success"), 0.0);
    } else if (r.params[0].second == "refused") {
      EXPECT_EQ(r.status, "failed");
      EXPECT_EQ(r.exit_code, 2);
      EXPECT_NE(r.reason.find("exit code 2: sylva: error:"), std::string::npos) << r.reason;
      EXPECT_NE(r.reason.find("refused"), std::string::npos) << r.reason;
      EXPECT_EQ(r.metrics.at("success"), 0.0);
    } else {
      EXPECT_EQ(r.status, "ok");
      EXPECT_EQ(r.metrics.at("success"), 1.0);
    }
  }
}

TEST(SweepRunner, RefusesAFolderOfAnotherSweep) {
  Folder f;
  RunSweep(f.Load("set: {duration_s: 1}\n"), f.Options(1));
  EXPECT_THROW(RunSweep(f.Load("set: {duration_s: 2}\n"), f.Options(1)), ConfigError);
}

TEST(SweepRunner, RefusesAFolderAnotherRunnerHolds) {
  Folder f;
  const Sweep sweep =
      f.Load("axes:\n  - {key: sim.lidar.range_sigma_m, values: [0.01, 0.02, 0.03, 0.04]}\n");
  const SweepOptions opt = f.Options(1);
  const pid_t runner = StartRunner(sweep, opt);
  ASSERT_GE(runner, 0);
  // Once the first runner has started a run, a second one on the folder is refused.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (ProcessesMentioning(opt.out + "/runs/") == 0 &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_THROW(RunSweep(sweep, opt), ConfigError);
  int status = 0;
  waitpid(runner, &status, 0);
  EXPECT_EQ(RunSweep(sweep, opt).skipped, 4);  // free again once it is done
}

}  // namespace
}  // namespace sylva::eval
