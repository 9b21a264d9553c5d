#include "eval/study/slurm.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "eval/config/config_error.hpp"
#include "eval/study/curves.hpp"
#include "eval/study/results_db.hpp"
#include "eval/study/run_process.hpp"
#include "eval/study/sweep_runner.hpp"

namespace sylva::eval {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

nlohmann::json ToJson(const RunRecord& r) {
  nlohmann::json params = nlohmann::json::array();
  for (const auto& [axis, label] : r.params) params.push_back({axis, label});
  return {{"id", r.id},
          {"seed", r.seed},
          {"status", r.status},
          {"reason", r.reason},
          {"exit_code", r.exit_code},
          {"wall_s", r.wall_s},
          {"finished_utc", r.finished_utc},
          {"folder", r.folder},
          {"metrics_json", r.metrics_json},
          {"params", params},
          {"metrics", r.metrics}};
}

RunRecord FromJson(const nlohmann::json& j) {
  RunRecord r;
  r.id = j.at("id").get<std::string>();
  r.seed = j.at("seed").get<std::uint64_t>();
  r.status = j.at("status").get<std::string>();
  r.reason = j.at("reason").get<std::string>();
  r.exit_code = j.at("exit_code").get<int>();
  r.wall_s = j.at("wall_s").get<double>();
  r.finished_utc = j.at("finished_utc").get<std::string>();
  r.folder = j.at("folder").get<std::string>();
  r.metrics_json = j.at("metrics_json").get<std::string>();
  for (const auto& p : j.at("params"))
    r.params.emplace_back(p.at(0).get<std::string>(), p.at(1).get<std::string>());
  r.metrics = j.at("metrics").get<std::map<std::string, double>>();
  return r;
}

// Written whole or not at all: a temporary file renamed over the record.
void WriteRecordFile(const fs::path& dir, const RunRecord& r) {
  fs::create_directories(dir);
  const fs::path tmp = dir / (r.id + ".json.tmp"), final_path = dir / (r.id + ".json");
  {
    std::ofstream f(tmp);
    f << ToJson(r).dump(1) << "\n";
    f.flush();
    if (!f) throw DbError(tmp.string() + ": cannot write the run's record");
  }
  fs::rename(tmp, final_path);
}

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

int GridPoints(const Sweep& sweep) {
  return static_cast<int>(ExpandSweep(sweep).size() / sweep.seeds.size());
}

std::string WriteSlurmScript(const Sweep& sweep, const std::string& sweep_file,
                             const std::string& out, const std::string& sylva,
                             const SlurmOptions& o) {
  const fs::path dir = fs::absolute(out);
  fs::create_directories(dir / "slurm");
  const std::string exe = fs::absolute(sylva.empty() ? SelfExe() : sylva).string();
  const std::string file = fs::absolute(sweep_file).string();
  std::ofstream(dir / "slurm" / "sweep_file") << file << "\n";
  std::ofstream(dir / "slurm" / "fingerprint") << SweepFingerprint(sweep) << "\n";
  const fs::path script = dir / "slurm" / "sweep.sbatch";
  std::ofstream f(script);
  f << "#!/bin/bash\n"
    << "# " << sweep.name << ": " << GridPoints(sweep) << " grid points x " << sweep.seeds.size()
    << " seeds, one array task per grid point.\n"
    << "# Submit with: sbatch " << script.string() << "\n"
    << "# When the tasks are done: " << exe << " sweep --merge " << dir.string() << "\n"
    << "#SBATCH --job-name=sylva-" << sweep.name << "\n"
    << "#SBATCH --array=0-" << GridPoints(sweep) - 1 << "\n"
    << "#SBATCH --output=" << (dir / "slurm" / "task-%a.log").string() << "\n"
    << "#SBATCH --cpus-per-task=" << o.cpus_per_task << "\n"
    << "#SBATCH --mem=" << o.memory << "\n"
    << "#SBATCH --time=" << o.time_limit << "\n";
  if (!o.partition.empty()) f << "#SBATCH --partition=" << o.partition << "\n";
  f << "exec " << ShellQuote(exe) << " sweep " << ShellQuote(file) << " --out "
    << ShellQuote(dir.string()) << " --task \"$SLURM_ARRAY_TASK_ID\"\n";
  f.close();
  fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  return script.string();
}

// The records in OUT/records belong to the sweep that --slurm wrote OUT/slurm for.
void CheckSlurmFingerprint(const Sweep& sweep, const std::string& out) {
  std::ifstream in(fs::path(out) / "slurm" / "fingerprint");
  std::string fingerprint;
  std::getline(in, fingerprint);
  if (fingerprint.empty())
    throw ConfigError(out + ": no slurm/fingerprint (not a folder written by sylva sweep --slurm)");
  if (fingerprint != SweepFingerprint(sweep))
    throw ConfigError(out +
                      ": its records are of another sweep (another base scenario or set); use a "
                      "new --out folder");
}

int RunSlurmTask(const Sweep& sweep, const std::string& out, int task, const std::string& sylva) {
  CheckSlurmFingerprint(sweep, out);
  const auto runs = ExpandSweep(sweep);
  const int points = GridPoints(sweep);
  if (task < 0 || task >= points)
    throw ConfigError("--task " + std::to_string(task) + ": the sweep has grid points 0 to " +
                      std::to_string(points - 1));
  const fs::path dir(out);
  fs::create_directories(dir / "runs");
  const std::string exe = sylva.empty() ? SelfExe() : sylva;
  int failed = 0;
  for (std::size_t k = 0; k < sweep.seeds.size(); ++k) {
    const SweepRun& r = runs[task * sweep.seeds.size() + k];
    if (fs::exists(dir / "records" / (r.id + ".json"))) continue;  // a requeued task: done before
    const auto start = Clock::now();
    const pid_t pid = StartRun(sweep, r, dir, exe);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
      if (errno != EINTR)
        throw DbError(std::string("sylva sweep: waiting for the run failed: ") +
                      std::strerror(errno));
    }
    const RunRecord rec = FinishRun(sweep, r, dir, status,
                                    std::chrono::duration<double>(Clock::now() - start).count());
    WriteRecordFile(dir / "records", rec);
    failed += rec.status == "ok" ? 0 : 1;
    std::fprintf(stderr, "%s %s %.1f s%s%s\n", r.id.c_str(), rec.status.c_str(), rec.wall_s,
                 rec.reason.empty() ? "" : ": ", rec.reason.c_str());
  }
  return failed;
}

SweepOutcome MergeRecords(const std::string& out, const std::string& sweep_file) {
  const auto t0 = Clock::now();
  const fs::path dir(out);
  std::string file = sweep_file;
  if (file.empty()) {
    std::ifstream in(dir / "slurm" / "sweep_file");
    std::getline(in, file);
    if (file.empty())
      throw ConfigError(out +
                        ": no slurm/sweep_file (not a folder written by sylva sweep --slurm)");
  }
  const Sweep sweep = LoadSweep(file);
  CheckSlurmFingerprint(sweep, out);
  ResultsDb db((dir / "results.sqlite").string());
  ClaimDatabase(db, sweep, out);
  std::set<std::string> ids;
  for (const auto& r : ExpandSweep(sweep)) ids.insert(r.id);
  SweepOutcome o;
  o.total = static_cast<int>(ids.size());
  std::vector<fs::path> files;
  if (fs::is_directory(dir / "records")) {
    for (const auto& e : fs::directory_iterator(dir / "records")) {
      if (e.path().extension() == ".json") files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  for (const auto& p : files) {
    RunRecord rec;
    try {
      rec = FromJson(nlohmann::json::parse(ReadFile(p)));
    } catch (const std::exception& e) {
      throw ConfigError(p.string() + ": not a run record (" + e.what() + ")");
    }
    if (!ids.count(rec.id)) continue;  // a grid point since removed from the sweep
    db.Record(rec);
    ++(rec.status == "ok" ? o.ok : o.failed);
    o.run_wall_s += rec.wall_s;
  }
  const Curves curves = ComputeCurves(sweep, db.Records());
  db.ReplaceCurves(curves.points, curves.summaries);
  o.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return o;
}

}  // namespace sylva::eval
