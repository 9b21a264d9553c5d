#include "eval/study/sweep.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include "eval/config/config_error.hpp"
#include "eval/scenario/scenario.hpp"

namespace sylva::eval {
namespace {

const std::string kScenarios = std::string(SYLVA_SOURCE_DIR) + "/scenarios";

Sweep Parse(const std::string& body) {
  return ParseSweep("base: under_canopy_loop.yaml\n" + body, "test_sweep.yaml", kScenarios);
}

std::string ErrorOf(const std::string& body) {
  try {
    Parse(body);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Sweep, GridTimesSeedsWithZippedAxis) {
  const Sweep s = Parse(
      "set: {duration_s: 20}\n"
      "axes:\n"
      "  - key: sim.lidar.range_sigma_m\n"
      "    values: [0.01, 0.03, 0.05]\n"
      "  - name: stack\n"
      "    zip:\n"
      "      system.back_end.enabled: [true, false]\n"
      "      system.loop_closure.enabled: [true, false]\n"
      "    labels: [full, front_end]\n"
      "seeds: 2\n");
  const auto runs = ExpandSweep(s);
  ASSERT_EQ(runs.size(), 3u * 2u * 2u);
  // Seeds fastest, then the last axis.
  EXPECT_EQ(runs[0].seed, 1u);
  EXPECT_EQ(runs[1].seed, 2u);
  EXPECT_EQ(runs[0].params[1].second, "full");
  EXPECT_EQ(runs[2].params[1].second, "front_end");
  EXPECT_EQ(runs[4].params[0].second, "0.03");
  // Zipped keys move together; overrides are set, axes, seed.
  const std::vector<std::string> want = {"duration_s=20", "sim.lidar.range_sigma_m=0.01",
                                         "system.back_end.enabled=false",
                                         "system.loop_closure.enabled=false", "seed=2"};
  EXPECT_EQ(runs[3].overrides, want);
  std::set<std::string> ids;
  for (const auto& r : runs) ids.insert(r.id);
  EXPECT_EQ(ids.size(), runs.size());
}

TEST(Sweep, IdsAreStableAndIndependentOfAxisOrder) {
  const Sweep s1 = Parse(
      "axes:\n  - {key: sim.lidar.range_sigma_m, values: [0.02]}\n  - {key: "
      "sim.lidar.dropout_strength_scale, values: [0.1]}\n");
  const Sweep s2 = Parse(
      "axes:\n  - {key: sim.lidar.dropout_strength_scale, values: [0.1]}\n  - {key: "
      "sim.lidar.range_sigma_m, values: [0.02]}\n");
  EXPECT_EQ(ExpandSweep(s1)[0].id, ExpandSweep(s2)[0].id);
  EXPECT_EQ(ExpandSweep(s1)[0].id,
            RunId({"sim.lidar.range_sigma_m=0.02", "sim.lidar.dropout_strength_scale=0.1"}, 1));
  EXPECT_NE(RunId({"a=1"}, 1), RunId({"a=1"}, 2));
  EXPECT_NE(RunId({"a=1"}, 1), RunId({"a=2"}, 1));
  EXPECT_EQ(RunId({"a=1"}, 1).size(), 17u);
  EXPECT_EQ(RunId({"a=1", "b=2"}, 1), RunId({"b=2", "a=1"}, 1));
}

TEST(Sweep, PerturbationKeysAddressListItemsByType) {
  const Sweep s =
      Parse("axes:\n  - key: perturb.outliers.ratio\n    values: [0, 0.1]\nseeds: [7]\n");
  const auto runs = ExpandSweep(s);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].seed, 7u);
  const Scenario sc = LoadScenario(s.base, runs[1].overrides);
  ASSERT_EQ(sc.perturb.size(), 1u);
  EXPECT_EQ(std::string(sc.perturb[0].type()), "outliers");
  EXPECT_DOUBLE_EQ(sc.perturb[0].As<sim::perturb::Outliers>()->ratio, 0.1);
  EXPECT_EQ(sc.seed, 7u);
}

TEST(Sweep, DefaultsWithoutAxes) {
  const Sweep s = Parse("");
  EXPECT_EQ(s.name, "test_sweep");
  ASSERT_EQ(ExpandSweep(s).size(), 1u);
  EXPECT_EQ(ExpandSweep(s)[0].seed, 1u);
  EXPECT_FALSE(s.metrics.empty());
}

TEST(Sweep, ErrorsNameFileLineAndKey) {
  EXPECT_NE(ErrorOf("axes:\n  - key: sim.lidar.bogus_key\n    values: [1]\n")
                .find("test_sweep.yaml:3: axes[0] (sim.lidar.bogus_key)"),
            std::string::npos)
      << ErrorOf("axes:\n  - key: sim.lidar.bogus_key\n    values: [1]\n");
  EXPECT_NE(ErrorOf("axes:\n  - key: flight.plan\n    values: [spiral]\n")
                .find("test_sweep.yaml:3: axes[0] (flight.plan)"),
            std::string::npos);
  EXPECT_NE(ErrorOf("axis: []\n").find("test_sweep.yaml:2: axis: unknown key"), std::string::npos);
  EXPECT_NE(ErrorOf("axes:\n  - name: s\n    zip:\n      a.b: [1, 2]\n      a.c: [1]\n")
                .find("test_sweep.yaml:6: axes[0].zip.a.c: has 1 values"),
            std::string::npos);
  EXPECT_NE(ErrorOf("axes:\n  - key: a.b\n    values: [1, 2]\n    labels: [x]\n")
                .find("axes[0].labels: has 1 labels for 2"),
            std::string::npos);
  EXPECT_NE(ErrorOf("axes:\n  - key: seed\n    values: [1, 2]\n").find("seeds come from"),
            std::string::npos);
  EXPECT_NE(ErrorOf("seeds: [1, x]\n").find("test_sweep.yaml:2: seeds[1]"), std::string::npos);
  EXPECT_NE(ErrorOf("seeds: 0\n").find("seeds: a count"), std::string::npos);
  EXPECT_NE(ErrorOf("metrics: [ate, rpe_trans_pct]\n")
                .find("test_sweep.yaml:2: metrics[0]: unknown metric 'ate'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("set: {sim.lidar.range_sigma_m: -1}\n")
                .find("test_sweep.yaml:2: set.sim.lidar.range_sigma_m"),
            std::string::npos)
      << ErrorOf("set: {sim.lidar.range_sigma_m: -1}\n");
  EXPECT_NE(ErrorOf("baseline: {stack: nn}\n").find("baseline.stack: no axis"), std::string::npos);
  // Two labels on the same values would be one run.
  EXPECT_NE(ErrorOf("axes:\n  - {key: duration_s, values: [30, 30], labels: [a, b]}\n")
                .find("step 2 repeats"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf("seeds: [99999999999999999999]\n").find("seeds[0]: expected a non-negative integer"),
      std::string::npos);
  EXPECT_NE(ErrorOf("name: noise study\n").find("name: 'noise study': letters"), std::string::npos);
  EXPECT_NE(ErrorOf("success: {ate_max_m: .inf}\n").find("success.ate_max_m"), std::string::npos);
  // A bad value for a perturb item is named at the axis that set it.
  const std::string p = ErrorOf("axes:\n  - key: perturb.outliers.ratio\n    values: [0, 2]\n");
  EXPECT_NE(
      p.find("test_sweep.yaml:3: axes[0] (perturb.outliers.ratio): --set perturb.outliers.ratio=2"),
      std::string::npos)
      << p;
  EXPECT_NE(ErrorOf("axes:\n  - {key: perturb.99999999999.ratio, values: [0]}\n")
                .find("no item 99999999999"),
            std::string::npos);
  EXPECT_NE(ErrorOf("seeds: 2\nseeds: 3\n").find("test_sweep.yaml:3: seeds: duplicate key"),
            std::string::npos);
  EXPECT_NE(ErrorOf("set: {duration_s: 5}\naxes:\n  - {key: duration_s, values: [1, 2]}\n")
                .find("key duration_s is in set too"),
            std::string::npos);
  try {
    ParseSweep("base: nothing_here.yaml\n", "s.yaml", kScenarios);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("s.yaml:1: base: no such scenario file"),
              std::string::npos);
  }
}

TEST(Sweep, EveryShippedSweepIsValid) {
  int n = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(SYLVA_SOURCE_DIR) + "/sweeps")) {
    if (e.path().extension() != ".yaml") continue;
    const Sweep s = LoadSweep(e.path().string());
    EXPECT_FALSE(ExpandSweep(s).empty()) << e.path();
    ++n;
  }
  EXPECT_GE(n, 11);  // 5 studies, their quick variants, ci-quick
}

}  // namespace
}  // namespace sylva::eval
