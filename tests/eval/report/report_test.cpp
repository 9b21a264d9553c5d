// Reports as a person sees them: made from a real run and from a sweep database, then opened
// in headless Chromium, which must render the page with every image.

#include "eval/report/report.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>

#include "eval/drive/run.hpp"
#include "eval/scenario/scenario.hpp"
#include "eval/study/results_db.hpp"
#include "tests/file_helpers.hpp"

namespace sylva::eval {
namespace {

namespace fs = std::filesystem;

// Chromium's DOM after load: the page's script puts the loaded and total image counts on <body>.
std::pair<int, int> RenderedImages(const fs::path& html) {
  const std::string cmd = "chromium --headless --no-sandbox --disable-gpu --dump-dom 'file://" +
                          html.string() + "' 2>/dev/null";
  std::FILE* p = popen(cmd.c_str(), "r");
  std::string dom;
  std::array<char, 4096> buf;
  for (std::size_t n; (n = std::fread(buf.data(), 1, buf.size(), p)) > 0;)
    dom.append(buf.data(), n);
  pclose(p);
  std::smatch loaded, total;
  const bool a = std::regex_search(dom, loaded, std::regex("data-images-loaded=\"(\\d+)\""));
  const bool b = std::regex_search(dom, total, std::regex("data-images-total=\"(\\d+)\""));
  if (!a || !b) return {-1, -1};
  return {std::stoi(loaded[1]), std::stoi(total[1])};
}

TEST(Report, RunReportRendersWithItsImages) {
  const fs::path dir = testing::FreshTestFolder("sylva_report_run");
  const Scenario s = DefaultScenario({"scene.size_m=[40,40]", "duration_s=3"});
  RunScenario(s, dir.string(), nullptr);
  ASSERT_EQ(WriteReport(ReportKind::kRun, dir.string()), "");
  const fs::path html = dir / "report" / "index.html";
  ASSERT_TRUE(fs::exists(html));
  std::ifstream in(html);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("data:image/png;base64,"), std::string::npos);  // self-contained
  EXPECT_EQ(text.find("http://"), std::string::npos);
  EXPECT_EQ(text.find("https://"), std::string::npos);
  const auto [loaded, total] = RenderedImages(html);
  EXPECT_GE(total, 3);  // trajectory, error over time, latency (and the map)
  EXPECT_EQ(loaded, total);
  fs::remove_all(dir);
}

TEST(Report, SweepReportRendersCurvesFromTheDatabase) {
  const fs::path dir = testing::FreshTestFolder("sylva_report_sweep");
  {
    ResultsDb db((dir / "results.sqlite").string());
    db.SetMeta({{"name", "hand"}, {"file", "hand.yaml"}, {"base", "base.yaml"}});
    for (int level : {0, 10, 20}) {
      for (int seed : {1, 2}) {
        RunRecord r;
        r.id = "r" + std::to_string(level) + "_" + std::to_string(seed);
        r.seed = seed;
        r.status = level == 20 && seed == 2 ? "failed" : "ok";
        if (r.status == "failed") r.reason = "exit code 1: sylva: failed: diverged";
        r.params = {{"noise", std::to_string(level)}};
        if (r.status == "ok") r.metrics = {{"ate_rmse_m", 0.1 + 0.01 * level}, {"success", 1}};
        db.Record(r);
      }
    }
    db.ReplaceCurves(
        {{"ate_rmse_m", "noise", "all", "0", 0, 2, 0.1, 0.05, 0.15},
         {"ate_rmse_m", "noise", "all", "10", 10, 2, 0.2, 0.15, 0.25},
         {"ate_rmse_m", "noise", "all", "20", 20, 1, 0.3, 0.3, 0.3}},
        {{"noise", "all", "auc_success", 0.875}, {"noise", "all", "first_failure", 20.0}});
  }
  ASSERT_EQ(WriteReport(ReportKind::kSweep, dir.string()), "");
  const fs::path html = dir / "report" / "index.html";
  std::ifstream in(html);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("diverged"), std::string::npos);     // the failed run and its reason
  EXPECT_NE(text.find("auc_success"), std::string::npos);  // the summaries
  const auto [loaded, total] = RenderedImages(html);
  EXPECT_GE(total, 1);  // the ATE curve at least
  EXPECT_EQ(loaded, total);
  fs::remove_all(dir);
}

TEST(Report, BadFolderIsOneLineError) {
  const std::string e = WriteReport(ReportKind::kSweep, "/nonexistent/sweep");
  EXPECT_NE(e.find("/nonexistent/sweep"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

}  // namespace
}  // namespace sylva::eval
