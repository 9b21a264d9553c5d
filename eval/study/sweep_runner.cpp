#include "eval/study/sweep_runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "eval/config/config_error.hpp"
#include "eval/study/curves.hpp"
#include "eval/study/results_db.hpp"

namespace sylva::eval {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string SelfExe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("sylva") : p.string();
}

// The last non-empty line of a run's stderr: its one-line error.
std::string LastLine(const fs::path& p) {
  std::istringstream in(ReadFile(p));
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  if (last.size() > 500) last = last.substr(0, 500) + "...";
  return last;
}

std::string Minutes(double s) {
  char buf[32];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  else
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  return buf;
}

pid_t Launch(const std::string& exe, const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid != 0) return pid;  // parent (or -1)
  // Child: die with the runner, output to the run's log, then become `sylva run`.
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(127);
  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    close(fd);
  }
  const int null_in = open("/dev/null", O_RDONLY);
  if (null_in >= 0) {
    dup2(null_in, STDIN_FILENO);
    close(null_in);
  }
  execv(exe.c_str(), argv.data());
  std::fprintf(stderr, "sylva sweep: cannot execute %s\n", exe.c_str());
  _exit(127);
}

// Clears the run's folder (whatever an unfinished earlier attempt left) and starts `sylva run`.
pid_t StartRun(const Sweep& sweep, const SweepRun& r, const fs::path& out, const std::string& exe) {
  const fs::path folder = out / "runs" / r.id;
  fs::remove_all(folder);
  fs::create_directories(folder);
  std::vector<std::string> args = {"run",           sweep.base, "--out",
                                   folder.string(), "--quiet",  "--no-report"};
  for (const auto& ov : r.overrides) args.insert(args.end(), {"--set", ov});
  const pid_t pid = Launch(exe, args, folder / "stderr.log");
  if (pid < 0) throw DbError("sylva sweep: fork failed");
  return pid;
}

// The record of a finished run from its wait status and folder.
RunRecord FinishRun(const Sweep& sweep, const SweepRun& r, const fs::path& out, int status,
                    double wall) {
  RunRecord rec;
  rec.id = r.id;
  rec.seed = r.seed;
  rec.params = r.params;
  rec.wall_s = wall;
  rec.finished_utc = UtcNow();
  rec.folder = (fs::path("runs") / r.id).string();
  const fs::path folder = out / rec.folder;
  rec.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  if (rec.exit_code != 0) {
    rec.status = "failed";
    rec.reason = WIFSIGNALED(status)
                     ? std::string("killed by signal ") + std::to_string(WTERMSIG(status))
                     : "exit code " + std::to_string(rec.exit_code);
    const std::string last = LastLine(folder / "stderr.log");
    if (!last.empty()) rec.reason += ": " + last;
  } else if (!fs::exists(folder / "metrics.json")) {
    rec.status = "failed";
    rec.reason = "exit code 0 but no metrics.json (the stack did not run: system.enabled false?)";
  } else {
    rec.metrics_json = ReadFile(folder / "metrics.json");
    rec.metrics = FlattenMetrics(rec.metrics_json);
    if (rec.metrics.empty()) {
      rec.status = "failed";
      rec.reason = "metrics.json unreadable";
    } else {
      const auto ate = rec.metrics.find("ate_rmse_m");
      const auto div = rec.metrics.find("diverged");
      const bool ok = ate != rec.metrics.end() && std::isfinite(ate->second) &&
                      ate->second <= sweep.success_ate_max_m &&
                      (div == rec.metrics.end() || div->second == 0);
      rec.metrics["success"] = ok ? 1 : 0;
    }
  }
  if (rec.status != "ok") rec.metrics["success"] = 0;
  rec.metrics["wall_s"] = wall;
  return rec;
}

// Checks that the folder's database belongs to this sweep, recording the sweep's identity in it
// the first time.
void ClaimDatabase(ResultsDb& db, const Sweep& sweep, const std::string& out) {
  const std::string fingerprint = SweepFingerprint(sweep);
  if (const auto existing = db.Meta("fingerprint"); existing && *existing != fingerprint) {
    throw ConfigError(out + ": holds the results of another sweep (" +
                      db.Meta("file").value_or("?") +
                      ", another base scenario or set); use a new --out folder");
  }
  if (!db.Meta("fingerprint")) {
    db.SetMeta({{"name", sweep.name},
                {"file", sweep.file},
                {"base", sweep.base},
                {"fingerprint", fingerprint},
                {"created_utc", UtcNow()},
                {"success_ate_max_m", std::to_string(sweep.success_ate_max_m)}});
  }
}

// An exclusive lock on DIR/.lock for as long as it lives: two runners on one folder would run
// the same runs into the same folders.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& dir) {
    fd_ = open((dir / ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw ConfigError(dir.string() + ": cannot create its .lock");
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      close(fd_);
      throw ConfigError(dir.string() + ": another sylva sweep is running in this folder");
    }
  }
  ~FolderLock() { close(fd_); }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace

std::string SweepFingerprint(const Sweep& sweep) {
  std::vector<std::string> set = sweep.set;
  std::sort(set.begin(), set.end());
  std::string text = ReadFile(sweep.base) + "\n--\n";
  for (const auto& s : set) text += s + "\n";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", sweep.success_ate_max_m);
  text += std::string("success.ate_max_m=") + buf;
  return RunId({text}, 0);
}

void ListSweep(const Sweep& sweep, const std::string& out, std::FILE* to) {
  std::map<std::string, std::string> status;
  if (fs::exists(fs::path(out) / "results.sqlite")) {
    ResultsDb db((fs::path(out) / "results.sqlite").string());
    for (const RunRecord& r : db.Records()) status[r.id] = r.status == "ok" ? "done" : "failed";
  }
  const auto runs = ExpandSweep(sweep);
  std::fprintf(to, "%s: %zu runs (%zu grid points x %zu seeds) of %s\n", sweep.name.c_str(),
               runs.size(), runs.size() / sweep.seeds.size(), sweep.seeds.size(),
               sweep.base.c_str());
  for (const SweepRun& r : runs) {
    std::string params;
    for (const auto& [axis, label] : r.params) params += "  " + axis + "=" + label;
    const auto it = status.find(r.id);
    std::fprintf(to, "%s  %-6s  seed=%llu%s\n", r.id.c_str(),
                 it == status.end() ? "to run" : it->second.c_str(),
                 static_cast<unsigned long long>(r.seed), params.c_str());
  }
}

SweepOutcome RunSweep(const Sweep& sweep, const SweepOptions& opt) {
  const auto t0 = Clock::now();
  const fs::path out(opt.out);
  fs::create_directories(out / "runs");
  const FolderLock lock(out);
  ResultsDb db((out / "results.sqlite").string());
  ClaimDatabase(db, sweep, opt.out);

  const std::vector<SweepRun> runs = ExpandSweep(sweep);
  std::map<std::string, std::string> finished;  // id -> status
  for (const RunRecord& r : db.Records()) finished[r.id] = r.status;
  std::vector<const SweepRun*> todo;
  SweepOutcome o;
  o.total = static_cast<int>(runs.size());
  for (const SweepRun& r : runs) {
    const auto it = finished.find(r.id);
    if (it != finished.end() && (it->second == "ok" || !opt.retry_failed)) {
      ++o.skipped;
      continue;
    }
    todo.push_back(&r);
  }
  if (opt.log) {
    std::fprintf(opt.log, "sweep %s: %d runs, %d finished before, %zu to run, %d at a time -> %s\n",
                 sweep.name.c_str(), o.total, o.skipped, todo.size(), opt.jobs,
                 (out / "results.sqlite").c_str());
  }
  const std::string exe = opt.sylva.empty() ? SelfExe() : opt.sylva;
  std::signal(SIGCHLD,
              SIG_DFL);  // an inherited SIG_IGN would reap the runs before waitpid sees them

  struct Running {
    const SweepRun* run;
    Clock::time_point start;
  };
  std::map<pid_t, Running> running;
  const bool tty = opt.log && isatty(fileno(opt.log));
  std::size_t next = 0;
  int done = 0;
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && static_cast<int>(running.size()) < std::max(1, opt.jobs)) {
      const SweepRun& r = *todo[next++];
      const pid_t pid = StartRun(sweep, r, out, exe);
      running[pid] = {&r, Clock::now()};
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw DbError(std::string("sylva sweep: waiting for the runs failed: ") +
                    std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const SweepRun& r = *it->second.run;
    const double wall = std::chrono::duration<double>(Clock::now() - it->second.start).count();
    running.erase(it);

    const RunRecord rec = FinishRun(sweep, r, out, status, wall);
    db.Record(rec);
    ++done;
    o.run_wall_s += wall;
    ++(rec.status == "ok" ? o.ok : o.failed);
    if (opt.log) {
      const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
      const double eta = elapsed / done * static_cast<double>(todo.size() - done);
      std::string what;
      if (rec.status == "ok") {
        for (const auto& m : sweep.metrics) {
          if (auto mi = rec.metrics.find(m); mi != rec.metrics.end()) {
            char buf[64];
            std::snprintf(buf, sizeof buf, "  %s %.4g", m.c_str(), mi->second);
            what += buf;
          }
        }
      } else {
        what = "  " + rec.reason;
      }
      std::string params;
      for (const auto& [axis, label] : r.params) params += axis + "=" + label + " ";
      if (tty) std::fprintf(opt.log, "\r\033[K");  // over the bar
      std::fprintf(
          opt.log, "[%d/%zu] %s %sseed=%llu: %s %.1f s%s  (%d failed, %zu running, ETA %s)\n", done,
          todo.size(), r.id.c_str(), params.c_str(), static_cast<unsigned long long>(r.seed),
          rec.status.c_str(), wall, what.c_str(), o.failed, running.size(), Minutes(eta).c_str());
      if (tty && static_cast<std::size_t>(done) < todo.size()) {
        // A bar under the lines on a terminal: done, failed, running, ETA.
        const int width = 30,
                  filled = static_cast<int>(width * done / static_cast<double>(todo.size()));
        std::fprintf(opt.log, "sweep [%s%s] %d/%zu done, %d failed, %zu running, ETA %s",
                     std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(),
                     done, todo.size(), o.failed, running.size(), Minutes(eta).c_str());
      }
      std::fflush(opt.log);
    }
  }
  // Curves and summaries over everything the database holds for this sweep.
  const Curves curves = ComputeCurves(sweep, db.Records());
  db.ReplaceCurves(curves.points, curves.summaries);
  o.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return o;
}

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
