#include "eval/study/results_db.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>

namespace sylva::eval {
namespace {

std::string TempDb(const std::string& name) {
  const auto p =
      std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid()) + ".sqlite");
  std::filesystem::remove(p);
  return p.string();
}

RunRecord Known() {
  RunRecord r;
  r.id = "r0123456789abcdef";
  r.seed = 3;
  r.status = "ok";
  r.exit_code = 0;
  r.wall_s = 12.5;
  r.finished_utc = "2026-12-15T10:00:00Z";
  r.folder = "runs/r0123456789abcdef";
  r.metrics_json =
      R"({"ate_rmse_m": 0.25, "diverged": false, "est_scans": {"ate_trans_m": {"rmse": 0.5}}, "stack": "x", "l": [1]})";
  r.metrics = FlattenMetrics(r.metrics_json);
  r.params = {{"noise", "10"}, {"stack", "full"}};
  return r;
}

TEST(ResultsDb, FlattensNumericLeavesDotted) {
  const auto m = FlattenMetrics(Known().metrics_json);
  ASSERT_EQ(m.size(), 3u);  // text and lists are not metrics
  EXPECT_DOUBLE_EQ(m.at("ate_rmse_m"), 0.25);
  EXPECT_DOUBLE_EQ(m.at("diverged"), 0.0);
  EXPECT_DOUBLE_EQ(m.at("est_scans.ate_trans_m.rmse"), 0.5);
  EXPECT_TRUE(FlattenMetrics("not json").empty());
}

TEST(ResultsDb, KnownRecordRoundTripsThroughTheSchema) {
  const std::string path = TempDb("sylva_db_roundtrip");
  {
    ResultsDb db(path);
    db.SetMeta({{"name", "s"}, {"fingerprint", "f1"}});
    db.Record(Known());
  }
  ResultsDb db(path);  // reopened: committed
  EXPECT_EQ(db.Meta("name").value_or(""), "s");
  EXPECT_FALSE(db.Meta("missing").has_value());
  ASSERT_TRUE(db.Has("r0123456789abcdef"));
  const auto recs = db.Records();
  ASSERT_EQ(recs.size(), 1u);
  const RunRecord& r = recs[0];
  EXPECT_EQ(r.seed, 3u);
  EXPECT_EQ(r.status, "ok");
  EXPECT_DOUBLE_EQ(r.wall_s, 12.5);
  EXPECT_EQ(r.folder, "runs/r0123456789abcdef");
  EXPECT_EQ(r.params, Known().params);
  EXPECT_DOUBLE_EQ(r.metrics.at("est_scans.ate_trans_m.rmse"), 0.5);

  // The schema as other tools (the report, sqlite3) read it.
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(
      sqlite3_prepare_v2(
          raw,
          "SELECT r.status, p.value, m.value FROM runs r JOIN params p ON p.run_id = r.id "
          "JOIN metrics m ON m.run_id = r.id WHERE p.axis = 'stack' AND m.name = 'ate_rmse_m'",
          -1, &st, nullptr),
      SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "ok");
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 1)), "full");
  EXPECT_DOUBLE_EQ(sqlite3_column_double(st, 2), 0.25);
  sqlite3_finalize(st);
  sqlite3_close(raw);
  std::filesystem::remove(path);
}

TEST(ResultsDb, RecordingARunAgainReplacesIt) {
  const std::string path = TempDb("sylva_db_replace");
  ResultsDb db(path);
  RunRecord r = Known();
  db.Record(r);
  r.status = "failed";
  r.reason = "exit code 2: bad";
  r.metrics = {{"wall_s", 1.0}};
  db.Record(r);
  const auto recs = db.Records();
  ASSERT_EQ(recs.size(), 1u);
  EXPECT_EQ(recs[0].status, "failed");
  EXPECT_EQ(recs[0].reason, "exit code 2: bad");
  EXPECT_EQ(recs[0].metrics.size(), 1u);
  EXPECT_EQ(db.Ids(), std::vector<std::string>{"r0123456789abcdef"});
  std::filesystem::remove(path);
}

TEST(ResultsDb, CurvesTablesAreReplacedWhole) {
  const std::string path = TempDb("sylva_db_curves");
  ResultsDb db(path);
  db.ReplaceCurves({{"ate_rmse_m", "noise", "all", "10", 10, 3, 0.2, 0.1, 0.3}},
                   {{"noise", "all", "first_failure", std::nullopt}});
  db.ReplaceCurves({{"ate_rmse_m", "noise", "all", "20", 20, 3, 0.4, 0.3, 0.5}}, {});
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(
      sqlite3_prepare_v2(raw, "SELECT level, mean, (SELECT COUNT(*) FROM summaries) FROM curves",
                         -1, &st, nullptr),
      SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "20");
  EXPECT_DOUBLE_EQ(sqlite3_column_double(st, 1), 0.4);
  EXPECT_EQ(sqlite3_column_int(st, 2), 0);
  EXPECT_EQ(sqlite3_step(st), SQLITE_DONE);
  sqlite3_finalize(st);
  sqlite3_close(raw);
  std::filesystem::remove(path);
}

TEST(ResultsDb, UnopenablePathIsAnError) {
  EXPECT_THROW(ResultsDb("/nonexistent/dir/results.sqlite"), DbError);
}

}  // namespace
}  // namespace sylva::eval
