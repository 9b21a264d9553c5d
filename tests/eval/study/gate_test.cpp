#include "eval/study/gate.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "eval/config/config_error.hpp"
#include "tests/file_helpers.hpp"

namespace sylva::eval {
namespace {

namespace fs = std::filesystem;

// A gate over a sweep of noise levels 0 and 10 x seeds 1, 2, in a temporary folder.
struct GateFiles {
  fs::path dir;
  GateFiles() {
    dir = testing::FreshTestFolder("sylva_gate");
    std::ofstream(dir / "sweep.yaml")
        << "name: g\nbase: " << SYLVA_SOURCE_DIR << "/scenarios/under_canopy_loop.yaml\n"
        << "axes:\n  - {key: perturb.noise.range_noise_pct, values: [0, 10], name: noise}\n"
        << "seeds: 2\nmetrics: [ate_rmse_m]\n";
  }
  ~GateFiles() { fs::remove_all(dir); }
  std::string Gate(const std::string& criteria) const {
    std::ofstream(dir / "gate.yaml") << "name: ci\nsweep: sweep.yaml\ncriteria:\n" << criteria;
    return (dir / "gate.yaml").string();
  }
};

std::vector<RunRecord> Records(const Sweep& s, double ate0, double ate10) {
  std::vector<RunRecord> out;
  for (const auto& r : ExpandSweep(s)) {
    RunRecord rec;
    rec.id = r.id, rec.seed = r.seed, rec.params = r.params;
    const double a = r.params[0].second == "0" ? ate0 : ate10;
    rec.metrics = {{"ate_rmse_m", a}, {"success", a <= 1.0 ? 1.0 : 0.0}};
    out.push_back(rec);
  }
  return out;
}

TEST(Gate, PassAndFailWithJUnit) {
  GateFiles f;
  const Gate g =
      LoadGate(f.Gate("  - {name: noise auc, summary: auc_success, min: 0.9}\n"
                      "  - {name: ATE at 10, metric: ate_rmse_m, level: 10, max: 0.3}\n"
                      "  - {name: mean ATE, metric: ate_rmse_m, max: 0.5}\n"));
  ASSERT_EQ(g.criteria.size(), 3u);
  EXPECT_EQ(g.criteria[0].level_axis, "noise");  // the only numeric axis

  auto recs = Records(g.sweep, 0.1, 0.2);
  auto res = EvaluateGate(g, recs, ComputeCurves(g.sweep, recs));
  ASSERT_EQ(res.size(), 3u);
  for (const auto& r : res) EXPECT_TRUE(r.passed) << r.message;
  EXPECT_NEAR(res[2].value.value(), 0.15, 1e-12);

  recs = Records(g.sweep, 0.1, 2.0);  // level 10 fails
  res = EvaluateGate(g, recs, ComputeCurves(g.sweep, recs));
  EXPECT_FALSE(res[0].passed);
  EXPECT_NEAR(res[0].value.value(), 0.5, 1e-12);
  EXPECT_FALSE(res[1].passed);
  EXPECT_EQ(res[1].message, "ate_rmse_m at noise=10 (all, mean over seeds) = 2 > max 0.3");
  EXPECT_FALSE(res[2].passed);

  const std::string xml = GateJUnit(g, res, 1.5);
  EXPECT_NE(xml.find("<testsuite name=\"ci\" tests=\"3\" failures=\"3\""), std::string::npos)
      << xml;
  EXPECT_NE(xml.find("<testcase classname=\"gate.ci\" name=\"ATE at 10\""), std::string::npos);
  EXPECT_NE(
      xml.find(
          "<failure message=\"ate_rmse_m at noise=10 (all, mean over seeds) = 2 &gt; max 0.3\""),
      std::string::npos);
}

TEST(Gate, NoRunsMeansNoValueAndFailure) {
  GateFiles f;
  const Gate g = LoadGate(f.Gate("  - {metric: ate_rmse_m, max: 0.5}\n"));
  const auto res = EvaluateGate(g, {}, Curves{});
  ASSERT_EQ(res.size(), 1u);
  EXPECT_FALSE(res[0].passed);
  EXPECT_FALSE(res[0].value.has_value());
  EXPECT_NE(res[0].message.find("no value"), std::string::npos);
}

TEST(Gate, ErrorsNameFileLineAndKey) {
  GateFiles f;
  const auto error = [&](const std::string& criteria) {
    try {
      LoadGate(f.Gate(criteria));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(error("  - {metric: ate_rmse_m}\n").find("gate.yaml:4: criteria[0]: give min, max"),
            std::string::npos);
  EXPECT_NE(error("  - {metric: rpe_trans_pct, max: 1}\n")
                .find("criteria[0].metric: the sweep does not collect"),
            std::string::npos);
  EXPECT_NE(
      error("  - {summary: auc, min: 1}\n").find("criteria[0].summary: unknown summary 'auc'"),
      std::string::npos);
  EXPECT_NE(error("  - {metric: ate_rmse_m, level: 5, max: 1}\n")
                .find("criteria[0].level: axis noise has no level 5"),
            std::string::npos);
  EXPECT_NE(error("  - {summary: auc_success, variant: stack=x, min: 1}\n")
                .find("no variant 'stack=x' (there are: all)"),
            std::string::npos);
  EXPECT_NE(error("  - {metric: ate_rmse_m, max: 1, colour: red}\n")
                .find("criteria[0].colour: unknown key"),
            std::string::npos);
  EXPECT_NE(error("  - {summary: ce:ate_rmse_m, max: 1}\n").find("ce needs the sweep's baseline"),
            std::string::npos);
  EXPECT_NE(error("  - {summary: auc_success, level: 10, min: 1}\n")
                .find("criteria[0].level: a summary covers every level"),
            std::string::npos);
}

TEST(Gate, FirstFailureWithNothingFailedPassesAMinimum) {
  GateFiles f;
  const Gate g = LoadGate(f.Gate("  - {summary: first_failure, min: 10}\n"));
  auto recs = Records(g.sweep, 0.1, 0.2);
  auto res = EvaluateGate(g, recs, ComputeCurves(g.sweep, recs));
  ASSERT_EQ(res.size(), 1u);
  EXPECT_TRUE(res[0].passed) << res[0].message;
  recs = Records(g.sweep, 3.0, 0.2);  // level 0 fails
  res = EvaluateGate(g, recs, ComputeCurves(g.sweep, recs));
  EXPECT_FALSE(res[0].passed);
  EXPECT_DOUBLE_EQ(res[0].value.value(), 0.0);
}

TEST(Gate, EveryShippedGateIsValid) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(std::string(SYLVA_SOURCE_DIR) + "/gates")) {
    if (e.path().extension() != ".yaml") continue;
    EXPECT_FALSE(LoadGate(e.path().string()).criteria.empty()) << e.path();
    ++n;
  }
  EXPECT_GE(n, 1);
}

}  // namespace
}  // namespace sylva::eval
