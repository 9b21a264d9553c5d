#include "eval/drive/slam_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "eval/drive/export.hpp"
#include "eval/metrics/tum.hpp"
#include "eval/scenario/scenario.hpp"
#include "tests/file_helpers.hpp"

namespace sylva::eval {
namespace {
namespace fs = std::filesystem;

TEST(SlamRun, RunsTheStackOnAnExportedDatasetAndScoresIt) {
  const fs::path data = fs::temp_directory_path() / "sylva_slam_run_data",
                 out = fs::temp_directory_path() / "sylva_slam_run_out";
  fs::remove_all(data);
  fs::remove_all(out);
  // The first 6 s of the under-canopy loop (hover, then off between the trunks).
  ExportDataset(LoadScenario(std::string(SYLVA_SOURCE_DIR) + "/scenarios/under_canopy_loop.yaml",
                             {"duration_s=6"}),
                data.string(), nullptr);
  const SlamSummary s =
      RunSlamOnDataset(OpenDataset(data.string()), graph::StackConfig{}, out.string(), nullptr);
  EXPECT_EQ(s.scans, 60);
  EXPECT_GE(s.keyframes, 2);
  EXPECT_EQ(ReadTum((out / "est_scans.tum").string()).size(), 60u);
  EXPECT_EQ(ReadTum((out / "est_keyframes.tum").string()).size(),
            static_cast<std::size_t>(s.keyframes));
  EXPECT_EQ(testing::Lines(out / "timing.csv").size(), 61u);
  const nlohmann::json m = nlohmann::json::parse(testing::Slurp(out / "metrics.json"));
  for (const char* key : {"ate_rmse_m", "ate_rot_rmse_deg", "rpe_trans_pct", "latency_ms_median",
                          "latency_ms_p95", "latency_ms_max", "realtime_factor", "peak_rss_mb",
                          "loop_closures", "degenerate_scans", "diverged"}) {
    EXPECT_TRUE(m.contains(key)) << key;
  }
  EXPECT_TRUE(s.scored);
  EXPECT_FALSE(s.diverged);
  EXPECT_LT(s.ate_rmse_m, 0.3);  // a few metres under the canopy
  EXPECT_EQ(m["back_end"]["window_solves"].get<int>(),
            s.keyframes);                                 // the back end ran at every keyframe
  EXPECT_GE(m["back_end"]["gnss_fixes"].get<int>(), 30);  // gnss.csv read: 5 Hz for 6 s
  EXPECT_GT(s.peak_rss_mb, 1);
  EXPECT_GT(s.latency_ms_max, 0);
  fs::remove_all(data);
  fs::remove_all(out);
}

TEST(SlamRun, ResilienceFromRejectedFeatureShares) {
  // 2 s of 10 Hz scans; 100 features each; the first second matches 90, the second 50.
  std::vector<msgs::TimeNs> stamps;
  std::vector<int> features, matched;
  for (int k = 0; k < 20; ++k) {
    stamps.push_back(k * 100'000'000LL);
    features.push_back(100);
    matched.push_back(k < 10 ? 90 : 50);
  }
  EXPECT_NEAR(Resilience(stamps, features, matched, 1.0, 1.0),
              0.5 * (std::exp(-0.1) + std::exp(-0.5)), 1e-12);
  EXPECT_NEAR(Resilience(stamps, features, features, 1.0, 3.0), 1.0, 1e-12);  // nothing rejected
  EXPECT_EQ(Resilience({}, {}, {}), 0.0);
}

TEST(SlamRun, ThroughputReplaysLatenciesAtTheSensorRate) {
  std::vector<msgs::TimeNs> stamps;
  for (int k = 0; k < 100; ++k) stamps.push_back(k * 100'000'000LL);
  EXPECT_DOUBLE_EQ(Throughput(stamps, std::vector<double>(100, 30.0), 0.1), 1.0);  // keeps up
  // 200 ms per 100 ms scan: by 10.1 s it has done about half (the queue started at 0.1 s).
  EXPECT_NEAR(Throughput(stamps, std::vector<double>(100, 200.0), 0.1), 0.5, 0.02);
  EXPECT_EQ(Throughput({}, {}, 0.1), 0.0);
}

}  // namespace
}  // namespace sylva::eval
