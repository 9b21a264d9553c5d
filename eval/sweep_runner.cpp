#include "eval/sweep_runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "eval/config_error.hpp"
#include "eval/curves.hpp"
#include "eval/results_db.hpp"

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
  if (s < 60) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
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
  if (null_in >= 0) dup2(null_in, STDIN_FILENO);
  execv(exe.c_str(), argv.data());
  std::fprintf(stderr, "sylva sweep: cannot execute %s\n", exe.c_str());
  _exit(127);
}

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
  std::fprintf(to, "%s: %zu runs (%zu grid points x %zu seeds) of %s\n", sweep.name.c_str(), runs.size(),
               runs.size() / sweep.seeds.size(), sweep.seeds.size(), sweep.base.c_str());
  for (const SweepRun& r : runs) {
    std::string params;
    for (const auto& [axis, label] : r.params) params += "  " + axis + "=" + label;
    const auto it = status.find(r.id);
    std::fprintf(to, "%s  %-6s  seed=%llu%s\n", r.id.c_str(), it == status.end() ? "to run" : it->second.c_str(),
                 static_cast<unsigned long long>(r.seed), params.c_str());
  }
}

SweepOutcome RunSweep(const Sweep& sweep, const SweepOptions& opt) {
  const auto t0 = Clock::now();
  const fs::path out(opt.out);
  fs::create_directories(out / "runs");
  ResultsDb db((out / "results.sqlite").string());
  const std::string fingerprint = SweepFingerprint(sweep);
  if (const auto existing = db.Meta("fingerprint"); existing && *existing != fingerprint) {
    throw ConfigError(opt.out + ": holds the results of another sweep (" + db.Meta("file").value_or("?") +
                      ", another base scenario or set); use a new --out folder");
  }
  if (!db.Meta("fingerprint")) {
    db.SetMeta({{"name", sweep.name}, {"file", sweep.file}, {"base", sweep.base}, {"fingerprint", fingerprint},
                {"created_utc", UtcNow()}, {"success_ate_max_m", std::to_string(sweep.success_ate_max_m)}});
  }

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
    std::fprintf(opt.log, "sweep %s: %d runs, %d finished before, %zu to run, %d at a time -> %s\n", sweep.name.c_str(),
                 o.total, o.skipped, todo.size(), opt.jobs, (out / "results.sqlite").c_str());
  }
  const std::string exe = opt.sylva.empty() ? SelfExe() : opt.sylva;

  struct Running {
    const SweepRun* run;
    Clock::time_point start;
  };
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  int done = 0;
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && static_cast<int>(running.size()) < std::max(1, opt.jobs)) {
      const SweepRun& r = *todo[next++];
      const fs::path folder = out / "runs" / r.id;
      fs::remove_all(folder);  // whatever an unfinished earlier attempt left
      fs::create_directories(folder);
      std::vector<std::string> args = {"run", sweep.base, "--out", folder.string(), "--quiet", "--no-report"};
      for (const auto& ov : r.overrides) args.insert(args.end(), {"--set", ov});
      const pid_t pid = Launch(exe, args, folder / "stderr.log");
      if (pid < 0) throw DbError("sylva sweep: fork failed");
      running[pid] = {&r, Clock::now()};
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const SweepRun& r = *it->second.run;
    const double wall = std::chrono::duration<double>(Clock::now() - it->second.start).count();
    running.erase(it);

    RunRecord rec;
    rec.id = r.id;
    rec.seed = r.seed;
    rec.params = r.params;
    rec.wall_s = wall;
    rec.finished_utc = UtcNow();
    rec.folder = (fs::path("runs") / r.id).string();
    const fs::path folder = out / rec.folder;
    if (WIFEXITED(status)) {
      rec.exit_code = WEXITSTATUS(status);
    } else {
      rec.exit_code = 128 + WTERMSIG(status);
    }
    if (rec.exit_code != 0) {
      rec.status = "failed";
      rec.reason = WIFSIGNALED(status) ? std::string("killed by signal ") + std::to_string(WTERMSIG(status))
                                       : "exit code " + std::to_string(rec.exit_code);
      const std::string last = LastLine(folder / "stderr.log");
      if (!last.empty()) rec.reason += ": " + last;
    } else if (fs::exists(folder / "metrics.json")) {
      rec.metrics_json = ReadFile(folder / "metrics.json");
      rec.metrics = FlattenMetrics(rec.metrics_json);
      if (rec.metrics.empty()) {
        rec.status = "failed";
        rec.reason = "metrics.json unreadable";
      } else {
        const auto ate = rec.metrics.find("ate_rmse_m");
        const auto div = rec.metrics.find("diverged");
        const bool ok = ate != rec.metrics.end() && std::isfinite(ate->second) && ate->second <= sweep.success_ate_max_m &&
                        (div == rec.metrics.end() || div->second == 0);
        rec.metrics["success"] = ok ? 1 : 0;
      }
    }
    rec.metrics["wall_s"] = wall;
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
      std::fprintf(opt.log, "[%d/%zu] %s %-6s %5.1f s%s  (%d failed, %zu running, ETA %s)\n", done, todo.size(),
                   r.id.c_str(), rec.status.c_str(), wall, what.c_str(), o.failed, running.size(), Minutes(eta).c_str());
      std::fflush(opt.log);
    }
  }
  // Curves and summaries over everything the database holds for this sweep.
  const Curves curves = ComputeCurves(sweep, db.Records());
  db.ReplaceCurves(curves.points, curves.summaries);
  o.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return o;
}

}  // namespace sylva::eval
