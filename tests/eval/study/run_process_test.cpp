#include "eval/study/run_process.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>

#include "eval/config/config_error.hpp"
#include "tests/eval/study/runner_folder.hpp"

namespace sylva::eval {
namespace {

namespace fs = std::filesystem;
using testing::Folder;

// A wait status as waitpid reports it.
int Exited(int code) { return code << 8; }

TEST(RunProcess, TheRecordSaysWhatTheRunLeft) {
  Folder f;
  const Sweep sweep = f.Load("seeds: 1\nsuccess: {ate_max_m: 0.5}\n");
  const SweepRun run = ExpandSweep(sweep).front();
  const fs::path out = f.dir / "out", folder = out / "runs" / run.id;
  fs::create_directories(folder);
  std::ofstream(folder / "stderr.log") << "progress\nsylva: error: x.yaml:3: seed: bad\n\n";
  RunRecord failed = FinishRun(sweep, run, out, Exited(2), 1.5);
  EXPECT_EQ(failed.status, "failed");
  EXPECT_EQ(failed.exit_code, 2);
  EXPECT_EQ(failed.reason, "exit code 2: sylva: error: x.yaml:3: seed: bad");  // its last line
  EXPECT_EQ(failed.metrics.at("success"), 0);
  EXPECT_EQ(failed.metrics.at("wall_s"), 1.5);
  const RunRecord silent = FinishRun(sweep, run, out, Exited(0), 1);
  EXPECT_EQ(silent.status, "failed");  // exit 0 but no metrics.json
  std::ofstream(folder / "metrics.json") << R"({"ate_rmse_m": 0.4, "diverged": false})";
  const RunRecord ok = FinishRun(sweep, run, out, Exited(0), 2);
  EXPECT_EQ(ok.status, "ok");
  EXPECT_EQ(ok.metrics.at("ate_rmse_m"), 0.4);
  EXPECT_EQ(ok.metrics.at("success"), 1);  // under the sweep's 0.5 m, not diverged
  EXPECT_EQ(ok.folder, (fs::path("runs") / run.id).string());
  std::ofstream(folder / "metrics.json") << R"({"ate_rmse_m": 0.6, "diverged": false})";
  EXPECT_EQ(FinishRun(sweep, run, out, Exited(0), 2).metrics.at("success"), 0);
}

TEST(RunProcess, ADatabaseBelongsToTheSweepThatClaimedItFirst) {
  Folder f;
  fs::create_directories(f.dir / "out");
  const std::string db_path = (f.dir / "out" / "results.sqlite").string();
  {
    ResultsDb db(db_path);
    ClaimDatabase(db, f.Load("seeds: 2\n"), "out");
    ClaimDatabase(db, f.Load("seeds: 3\n"), "out");  // more seeds: the same sweep, resumed
  }
  ResultsDb db(db_path);
  EXPECT_EQ(db.Meta("name").value_or(""), "t");
  EXPECT_THROW(ClaimDatabase(db, f.Load("set: {duration_s: 2}\n"), "out"), ConfigError);
}

TEST(RunProcess, StartsTheRunInAClearedFolderAndReadsItsFiles) {
  Folder f;
  const Sweep sweep = f.Load("seeds: 1\n");
  const SweepRun run = ExpandSweep(sweep).front();
  const fs::path folder = f.dir / "out" / "runs" / run.id;
  fs::create_directories(folder);
  std::ofstream(folder / "stale.txt") << "from an earlier attempt";
  const pid_t pid = StartRun(sweep, run, f.dir / "out", "/bin/true");
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_FALSE(fs::exists(folder / "stale.txt"));
  EXPECT_TRUE(fs::exists(folder / "stderr.log"));
  std::ofstream(f.dir / "note.txt") << "a\nb";
  EXPECT_EQ(ReadFile(f.dir / "note.txt"), "a\nb");
  EXPECT_EQ(UtcNow().size(), 20u);  // 2026-12-19T01:02:03Z
}

}  // namespace
}  // namespace sylva::eval
