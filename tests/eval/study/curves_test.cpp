#include "eval/study/curves.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sylva::eval {
namespace {

// Noise levels 0, 10, 20 x stack {full, nn} x seeds 1, 2; nn (the baseline) has twice full's
// error; full's seed 2 fails at level 20.
Sweep HandSweep() {
  return ParseSweep(
      "base: under_canopy_loop.yaml\n"
      "axes:\n"
      "  - {key: perturb.noise.range_noise_pct, values: [0, 10, 20], name: noise}\n"
      "  - {name: stack, zip: {system.loop_closure.enabled: [true, false]}, labels: [full, nn]}\n"
      "seeds: 2\n"
      "metrics: [ate_rmse_m]\n"
      "baseline: {stack: nn}\n",
      "hand.yaml", std::string(SYLVA_SOURCE_DIR) + "/scenarios");
}

std::vector<RunRecord> HandRecords(const Sweep& s) {
  std::vector<RunRecord> out;
  for (const SweepRun& r : ExpandSweep(s)) {
    RunRecord rec;
    rec.id = r.id;
    rec.seed = r.seed;
    rec.params = r.params;
    const double level = std::stod(r.params[0].second);
    const bool nn = r.params[1].second == "nn";
    double ate = 0.1 + 0.01 * level + (r.seed == 2 ? 0.02 : 0.0);
    if (nn) ate *= 2;
    if (!nn && level == 20 && r.seed == 2) {
      rec.status = "failed";
      rec.reason = "exit code 1";
    } else {
      rec.metrics = {{"ate_rmse_m", ate}, {"success", 1.0}, {"diverged", 0.0}};
    }
    out.push_back(rec);
  }
  return out;
}

TEST(Curves, MeanAndStudentInterval) {
  const auto [m, h] = MeanInterval({0.1, 0.12});
  EXPECT_NEAR(m, 0.11, 1e-12);
  EXPECT_NEAR(h, 12.706 * std::sqrt(0.0002) / std::sqrt(2.0), 1e-9);
  EXPECT_EQ(MeanInterval({3.0}).second, 0.0);
  EXPECT_TRUE(std::isnan(MeanInterval({}).first));
}

TEST(Curves, PointsPerVariantAndLevel) {
  const Sweep s = HandSweep();
  const Curves c = ComputeCurves(s, HandRecords(s));
  EXPECT_NEAR(FindPoint(c, "ate_rmse_m", "noise", "stack=full", 0).value(), 0.11, 1e-12);
  EXPECT_NEAR(FindPoint(c, "ate_rmse_m", "noise", "stack=full", 10).value(), 0.21, 1e-12);
  EXPECT_NEAR(FindPoint(c, "ate_rmse_m", "noise", "stack=full", 20).value(), 0.30,
              1e-12);  // the failed seed has no ATE
  EXPECT_NEAR(FindPoint(c, "ate_rmse_m", "noise", "stack=nn", 20).value(), 0.62, 1e-12);
  EXPECT_NEAR(FindPoint(c, "success", "noise", "stack=full", 20).value(), 0.5, 1e-12);
  EXPECT_FALSE(FindPoint(c, "ate_rmse_m", "noise", "stack=full", 5).has_value());
  int checked = 0;
  for (const auto& p : c.points) {
    if (p.metric == "ate_rmse_m" && p.variant == "stack=full" && p.level == "0") {
      EXPECT_EQ(p.n, 2);
      EXPECT_NEAR(p.ci_high - p.mean, 0.12706, 1e-4);  // t(1) 12.706 x sd 0.01414 / sqrt(2)
      EXPECT_NEAR(p.mean - p.ci_low, 0.12706, 1e-4);
      ++checked;
    }
    if (p.metric == "ate_rmse_m" && p.variant == "stack=full" && p.level == "20") {
      EXPECT_EQ(p.n, 1);  // one seed failed
      EXPECT_EQ(p.ci_high, p.mean);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 2);
  // The stack axis is not numeric: no curves along it.
  for (const auto& p : c.points) EXPECT_EQ(p.level_axis, "noise");
}

TEST(Curves, Summaries) {
  const Sweep s = HandSweep();
  const Curves c = ComputeCurves(s, HandRecords(s));
  // Success 1, 1, 0.5 over levels 0, 10, 20: (10 + 7.5) / 20.
  EXPECT_NEAR(FindSummary(c, "noise", "stack=full", "auc_success").value(), 0.875, 1e-12);
  EXPECT_NEAR(FindSummary(c, "noise", "stack=nn", "auc_success").value(), 1.0, 1e-12);
  EXPECT_NEAR(FindSummary(c, "noise", "stack=full", "first_failure").value(), 20.0, 1e-12);
  EXPECT_TRUE(
      std::isinf(FindSummary(c, "noise", "stack=nn", "first_failure").value()));  // nothing failed
  // Corruption error against nn: (0.11 + 0.21 + 0.30) / (0.22 + 0.42 + 0.62).
  EXPECT_NEAR(FindSummary(c, "noise", "stack=full", "ce:ate_rmse_m").value(), 0.62 / 1.26, 1e-12);
  EXPECT_NEAR(FindSummary(c, "noise", "stack=nn", "ce:ate_rmse_m").value(), 1.0, 1e-12);
  // Relative robustness: clean over the mean of the rest.
  EXPECT_NEAR(FindSummary(c, "noise", "stack=nn", "rr:ate_rmse_m").value(), 0.22 / 0.52, 1e-12);
  // ETH3D: mean of (1 - ATE) over runs whose ATE is under the 1 m threshold.
  EXPECT_NEAR(FindSummary(c, "noise", "stack=nn", "eth3d_auc").value(), 1 - 0.42, 0.005);
  EXPECT_LT(FindSummary(c, "noise", "stack=full", "eth3d_auc").value(),
            1 - 0.21 * 5 / 6);  // the failed run scores 0
}

TEST(Curves, ABaselineOnTheLevelAxisGivesNoCorruptionError) {
  Sweep s = HandSweep();
  s.baseline = {{"noise", "0"}};
  const Curves c = ComputeCurves(s, HandRecords(s));
  EXPECT_FALSE(FindSummary(c, "noise", "stack=full", "ce:ate_rmse_m").has_value());
  EXPECT_TRUE(FindSummary(c, "noise", "stack=full", "rr:ate_rmse_m").has_value());
}

TEST(Curves, MissingRunsAreLeftOut) {
  const Sweep s = HandSweep();
  auto recs = HandRecords(s);
  recs.resize(2);  // only full at level 0
  const Curves c = ComputeCurves(s, recs);
  EXPECT_TRUE(FindPoint(c, "ate_rmse_m", "noise", "stack=full", 0).has_value());
  EXPECT_FALSE(FindPoint(c, "ate_rmse_m", "noise", "stack=full", 10).has_value());
  EXPECT_NEAR(FindSummary(c, "noise", "stack=full", "auc_success").value(), 1.0,
              1e-12);  // one level: its rate
}

}  // namespace
}  // namespace sylva::eval
