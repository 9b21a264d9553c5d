#include "eval/study/results_db.hpp"

#include <sqlite3.h>

#include <nlohmann/json.hpp>

namespace sylva::eval {
namespace {

constexpr const char* kSchema = R"(
CREATE TABLE IF NOT EXISTS sweep (key TEXT PRIMARY KEY, value TEXT);
CREATE TABLE IF NOT EXISTS runs (
  id TEXT PRIMARY KEY, seed INTEGER NOT NULL, status TEXT NOT NULL CHECK (status IN ('ok', 'failed')),
  reason TEXT, exit_code INTEGER, wall_s REAL, finished_utc TEXT, folder TEXT, metrics_json TEXT);
CREATE TABLE IF NOT EXISTS params (
  run_id TEXT NOT NULL REFERENCES runs(id), axis TEXT NOT NULL, value TEXT, PRIMARY KEY (run_id, axis));
CREATE TABLE IF NOT EXISTS metrics (
  run_id TEXT NOT NULL REFERENCES runs(id), name TEXT NOT NULL, value REAL, PRIMARY KEY (run_id, name));
CREATE TABLE IF NOT EXISTS curves (
  metric TEXT NOT NULL, level_axis TEXT NOT NULL, variant TEXT NOT NULL, level TEXT NOT NULL, level_value REAL,
  n INTEGER, mean REAL, ci_low REAL, ci_high REAL, PRIMARY KEY (metric, level_axis, variant, level));
CREATE TABLE IF NOT EXISTS summaries (
  level_axis TEXT NOT NULL, variant TEXT NOT NULL, name TEXT NOT NULL, value REAL,
  PRIMARY KEY (level_axis, variant, name));
)";

// A prepared statement that finalises itself.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK)
      throw DbError(std::string("sqlite: ") + sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(s_); }
  Statement& Bind(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& Bind(int i, double v) {
    sqlite3_bind_double(s_, i, v);
    return *this;
  }
  Statement& Bind(int i, std::int64_t v) {
    sqlite3_bind_int64(s_, i, v);
    return *this;
  }
  bool Step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE) throw DbError(std::string("sqlite: ") + sqlite3_errmsg(db_));
    return false;
  }
  void Run() {
    Step();
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  std::string Text(int col) const {
    const auto* t = sqlite3_column_text(s_, col);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  double Real(int col) const { return sqlite3_column_double(s_, col); }
  std::int64_t Int(int col) const { return sqlite3_column_int64(s_, col); }

 private:
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

void Flatten(const nlohmann::json& j, const std::string& prefix,
             std::map<std::string, double>* out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      Flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
  } else if (j.is_boolean()) {
    (*out)[prefix] = j.get<bool>() ? 1.0 : 0.0;
  } else if (j.is_number()) {
    (*out)[prefix] = j.get<double>();
  }
}

}  // namespace

std::map<std::string, double> FlattenMetrics(const std::string& json_text) {
  std::map<std::string, double> out;
  const nlohmann::json j = nlohmann::json::parse(json_text, nullptr, false);
  if (!j.is_discarded()) Flatten(j, "", &out);
  return out;
}

ResultsDb::ResultsDb(const std::string& path) : path_(path) {
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw DbError(path + ": cannot open the results database: " + msg);
  }
  sqlite3_busy_timeout(db_, 10000);
  try {
    // Rollback journal with full syncs: a commit survives the process being killed (and power
    // loss).
    Exec("PRAGMA synchronous = FULL;");
    Exec(kSchema);
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

ResultsDb::~ResultsDb() { sqlite3_close(db_); }

void ResultsDb::Rollback() const {
  // SQLite may have rolled back already (a full disk, an I/O error): then there is nothing to do,
  // and the error that got here is the one to report.
  if (!sqlite3_get_autocommit(db_)) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
}

void ResultsDb::Exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "error";
    sqlite3_free(err);
    throw DbError(path_ + ": " + msg);
  }
}

std::optional<std::string> ResultsDb::Meta(const std::string& key) const {
  Statement s(db_, "SELECT value FROM sweep WHERE key = ?");
  s.Bind(1, key);
  if (s.Step()) return s.Text(0);
  return std::nullopt;
}

void ResultsDb::SetMeta(const std::map<std::string, std::string>& values) {
  Exec("BEGIN IMMEDIATE");
  try {
    Statement s(db_, "INSERT OR REPLACE INTO sweep (key, value) VALUES (?, ?)");
    for (const auto& [k, v] : values) s.Bind(1, k).Bind(2, v).Run();
    Exec("COMMIT");
  } catch (...) {
    Rollback();
    throw;
  }
}

void ResultsDb::Record(const RunRecord& r) {
  Exec("BEGIN IMMEDIATE");
  try {
    Statement del_p(db_, "DELETE FROM params WHERE run_id = ?"),
        del_m(db_, "DELETE FROM metrics WHERE run_id = ?");
    del_p.Bind(1, r.id).Run();
    del_m.Bind(1, r.id).Run();
    Statement run(db_,
                  "INSERT OR REPLACE INTO runs (id, seed, status, reason, exit_code, wall_s, "
                  "finished_utc, folder, metrics_json) "
                  "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
    run.Bind(1, r.id)
        .Bind(2, static_cast<std::int64_t>(r.seed))
        .Bind(3, r.status)
        .Bind(4, r.reason);
    run.Bind(5, static_cast<std::int64_t>(r.exit_code))
        .Bind(6, r.wall_s)
        .Bind(7, r.finished_utc)
        .Bind(8, r.folder);
    run.Bind(9, r.metrics_json).Run();
    Statement p(db_, "INSERT INTO params (run_id, axis, value) VALUES (?, ?, ?)");
    for (const auto& [axis, value] : r.params) p.Bind(1, r.id).Bind(2, axis).Bind(3, value).Run();
    Statement m(db_, "INSERT INTO metrics (run_id, name, value) VALUES (?, ?, ?)");
    for (const auto& [name, value] : r.metrics) m.Bind(1, r.id).Bind(2, name).Bind(3, value).Run();
    Exec("COMMIT");
  } catch (...) {
    Rollback();
    throw;
  }
}

bool ResultsDb::Has(const std::string& id) const {
  Statement s(db_, "SELECT 1 FROM runs WHERE id = ?");
  s.Bind(1, id);
  return s.Step();
}

std::vector<std::string> ResultsDb::Ids() const {
  std::vector<std::string> out;
  Statement s(db_, "SELECT id FROM runs ORDER BY id");
  while (s.Step()) out.push_back(s.Text(0));
  return out;
}

std::vector<RunRecord> ResultsDb::Records() const {
  std::vector<RunRecord> out;
  std::map<std::string, std::size_t> at;
  {
    Statement s(db_,
                "SELECT id, seed, status, reason, exit_code, wall_s, finished_utc, folder, "
                "metrics_json FROM runs ORDER BY id");
    while (s.Step()) {
      RunRecord r;
      r.id = s.Text(0);
      r.seed = static_cast<std::uint64_t>(s.Int(1));
      r.status = s.Text(2), r.reason = s.Text(3);
      r.exit_code = static_cast<int>(s.Int(4));
      r.wall_s = s.Real(5);
      r.finished_utc = s.Text(6), r.folder = s.Text(7), r.metrics_json = s.Text(8);
      at[r.id] = out.size();
      out.push_back(std::move(r));
    }
  }
  Statement p(db_, "SELECT run_id, axis, value FROM params ORDER BY run_id, rowid");
  while (p.Step()) {
    if (auto it = at.find(p.Text(0)); it != at.end())
      out[it->second].params.emplace_back(p.Text(1), p.Text(2));
  }
  Statement m(db_, "SELECT run_id, name, value FROM metrics");
  while (m.Step()) {
    if (auto it = at.find(m.Text(0)); it != at.end())
      out[it->second].metrics[m.Text(1)] = m.Real(2);
  }
  return out;
}

void ResultsDb::ReplaceCurves(const std::vector<CurvePoint>& points,
                              const std::vector<CurveSummary>& summaries) {
  Exec("BEGIN IMMEDIATE");
  try {
    Exec("DELETE FROM curves; DELETE FROM summaries;");
    Statement c(db_,
                "INSERT INTO curves (metric, level_axis, variant, level, level_value, n, mean, "
                "ci_low, ci_high) "
                "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
    for (const CurvePoint& p : points) {
      c.Bind(1, p.metric)
          .Bind(2, p.level_axis)
          .Bind(3, p.variant)
          .Bind(4, p.level)
          .Bind(5, p.level_value);
      c.Bind(6, static_cast<std::int64_t>(p.n))
          .Bind(7, p.mean)
          .Bind(8, p.ci_low)
          .Bind(9, p.ci_high)
          .Run();
    }
    Statement m(db_,
                "INSERT INTO summaries (level_axis, variant, name, value) VALUES (?, ?, ?, ?)");
    for (const CurveSummary& x : summaries) {
      m.Bind(1, x.level_axis).Bind(2, x.variant).Bind(3, x.name);
      if (x.value) m.Bind(4, *x.value);  // else NULL
      m.Run();
    }
    Exec("COMMIT");
  } catch (...) {
    Rollback();
    throw;
  }
}

}  // namespace sylva::eval
