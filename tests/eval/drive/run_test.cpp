#include "eval/drive/run.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "eval/metrics/tum.hpp"
#include "sim/flight/flight_plan.hpp"
#include "tests/file_helpers.hpp"

namespace sylva::eval {
namespace {

namespace fs = std::filesystem;

using sylva::testing::Slurp;
// A 40 m forest and a 20 s waypoint flight: the whole pipeline in about a second.
Scenario Small(std::uint64_t seed) {
  return DefaultScenario({"scene.size_m=[40, 40]", "flight.plan=waypoints",
                          "flight.waypoints.points=[[-10, -10, 35], [10, 10, 35]]",
                          "seed=" + std::to_string(seed)});
}

TEST(Run, WritesTheRunFolder) {
  const fs::path dir = fs::temp_directory_path() / "sylva_run_test";
  fs::remove_all(dir);
  const RunSummary r = RunScenario(Small(1), dir.string(), nullptr);
  for (const char* f : {"scenario.yaml", "gt.tum", "topdown.png", "run.log", "run.json"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  // gt.tum at the default 100 Hz: one line per 10 ms of flight, plus the first.
  std::ifstream gt(dir / "gt.tum");
  long lines = 0;
  for (std::string l; std::getline(gt, l);) ++lines;
  EXPECT_NEAR(lines, r.flight.sim_seconds * 100 + 1, 2);
  EXPECT_GT(r.plan_length_m, 28.0);  // the 28.3 m diagonal
  EXPECT_GT(r.flight.realtime_factor, 1.0);
  EXPECT_NE(Slurp(dir / "run.log").find("flight "), std::string::npos);
  EXPECT_EQ(ParseScenario(Slurp(dir / "scenario.yaml"), "resolved").seed, 1u);
  fs::remove_all(dir);
}

TEST(Run, RunsTheStackInLockstepAndScoresIt) {
  const fs::path dir = fs::temp_directory_path() / "sylva_run_stack";
  fs::remove_all(dir);
  const RunSummary r = RunScenario(Small(2), dir.string(), nullptr);
  ASSERT_TRUE(r.stack_ran);
  for (const char* f : {"est_scans.tum", "est_keyframes.tum", "timing.csv", "metrics.json"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_EQ(r.slam.scans, static_cast<int>(ReadTum((dir / "est_scans.tum").string()).size()));
  EXPECT_NEAR(r.slam.scans, r.flight.sim_seconds * 10, 2);  // every scan of the flight, 10 Hz
  EXPECT_TRUE(r.slam.scored);
  EXPECT_NE(Slurp(dir / "run.log").find("stack "), std::string::npos);
  EXPECT_NE(Slurp(dir / "metrics.json").find("\"ate_rmse_m\""), std::string::npos);
  // Switched off: the truth only.
  fs::remove_all(dir);
  Scenario off = Small(2);
  off.system.enabled = false;
  EXPECT_FALSE(RunScenario(off, dir.string(), nullptr).stack_ran);
  EXPECT_FALSE(fs::exists(dir / "metrics.json"));
  fs::remove_all(dir);
}

TEST(Run, SameScenarioAndSeedGiveIdenticalFiles) {
  const fs::path a = fs::temp_directory_path() / "sylva_run_a",
                 b = fs::temp_directory_path() / "sylva_run_b";
  RunScenario(Small(5), a.string(), nullptr);
  RunScenario(Small(5), b.string(), nullptr);
  EXPECT_EQ(Slurp(a / "gt.tum"), Slurp(b / "gt.tum"));
  EXPECT_EQ(Slurp(a / "scenario.yaml"), Slurp(b / "scenario.yaml"));
  EXPECT_EQ(Slurp(a / "topdown.png"), Slurp(b / "topdown.png"));
  // The stack's estimates too (its timings are the machine's, not the scenario's).
  EXPECT_EQ(Slurp(a / "est_scans.tum"), Slurp(b / "est_scans.tum"));
  EXPECT_EQ(Slurp(a / "est_keyframes.tum"), Slurp(b / "est_keyframes.tum"));
  RunScenario(Small(6), b.string(), nullptr);  // another seed: another forest
  EXPECT_NE(Slurp(a / "topdown.png"), Slurp(b / "topdown.png"));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Run, ARefusedPlanKeepsWhatWasWritten) {
  const fs::path dir = fs::temp_directory_path() / "sylva_run_refused";
  fs::remove_all(dir);
  Scenario s = Small(1);
  s.flight.waypoints.points = {{-10, 0, 0.5}, {10, 0, 0.5}};  // through the undergrowth
  EXPECT_THROW(RunScenario(s, dir.string(), nullptr), sim::PlanError);
  EXPECT_TRUE(fs::exists(dir / "scenario.yaml"));
  EXPECT_NE(Slurp(dir / "run.log").find("world"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "gt.tum"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sylva::eval
