#pragma once
// A sweep's results database (DIR/results.sqlite). One committed transaction per finished run,
// so that a sweep killed at any moment keeps every run it finished and none half-written.
//
//   sweep(key TEXT PRIMARY KEY, value TEXT)        name, file, base, fingerprint, created_utc
//   runs(id TEXT PRIMARY KEY, seed INTEGER, status TEXT ('ok' | 'failed'), reason TEXT,
//        exit_code INTEGER, wall_s REAL, finished_utc TEXT, folder TEXT, metrics_json TEXT)
//   params(run_id TEXT, axis TEXT, value TEXT, PRIMARY KEY (run_id, axis))
//   metrics(run_id TEXT, name TEXT, value REAL, PRIMARY KEY (run_id, name))
//        every number and true/false leaf of the run's metrics.json, dotted
//        (est_scans.ate_trans_m.rmse), plus success and wall_s
//   curves(metric, level_axis, variant, level, level_value, n, mean, ci_low, ci_high)
//   summaries(level_axis, variant, name, value)        see eval/study/curves.hpp

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

struct sqlite3;

namespace sylva::eval {

struct RunRecord {
  std::string id;
  std::uint64_t seed = 0;
  std::string status = "ok";  // "ok" or "failed"
  std::string reason;         // why it failed
  int exit_code = 0;
  double wall_s = 0;
  std::string finished_utc;
  std::string folder;        // relative to the sweep folder
  std::string metrics_json;  // metrics.json as written by the run ("" when none)
  std::vector<std::pair<std::string, std::string>> params;  // axis -> label
  std::map<std::string, double> metrics;
};

// A robustness-curve point and a curve summary (eval/study/curves.hpp computes them).
struct CurvePoint {
  std::string metric, level_axis, variant, level;
  double level_value = 0;
  int n = 0;
  double mean = 0, ci_low = 0, ci_high = 0;
};

struct CurveSummary {
  std::string level_axis, variant, name;
  std::optional<double> value;  // absent: undefined (NULL in the database)
};

class DbError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ResultsDb {
 public:
  // Opens (creating the schema when new) the database at `path`. Throws DbError.
  explicit ResultsDb(const std::string& path);
  ~ResultsDb();
  ResultsDb(const ResultsDb&) = delete;
  ResultsDb& operator=(const ResultsDb&) = delete;

  std::optional<std::string> Meta(const std::string& key) const;
  void SetMeta(const std::map<std::string, std::string>& values);  // one transaction
  // One transaction: the run, its parameters and metrics (replacing an earlier record of it).
  void Record(const RunRecord& run);
  bool Has(const std::string& id) const;
  std::vector<std::string> Ids() const;
  std::vector<RunRecord> Records() const;  // by id
  // Replaces the curves and summaries tables (one transaction).
  void ReplaceCurves(const std::vector<CurvePoint>& points,
                     const std::vector<CurveSummary>& summaries);

 private:
  void Exec(const std::string& sql) const;
  void Rollback() const;
  sqlite3* db_ = nullptr;
  std::string path_;
};

// Flattens a metrics.json text into dotted numeric leaves (true/false as 1/0); lists are skipped.
std::map<std::string, double> FlattenMetrics(const std::string& json_text);

}  // namespace sylva::eval
