#include "eval/study/sweep_runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

#include "eval/config/config_error.hpp"
#include "eval/study/curves.hpp"
#include "eval/study/results_db.hpp"
#include "eval/study/run_process.hpp"

namespace sylva::eval {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string Minutes(double s) {
  char buf[32];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  else
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  return buf;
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

// The runs still to run (the others counted as skipped in `o`): those without a record, and the
// failed ones when retrying.
std::vector<const SweepRun*> ToRun(const std::vector<SweepRun>& runs, ResultsDb& db,
                                   bool retry_failed, SweepOutcome* o) {
  std::map<std::string, std::string> finished;  // id -> status
  for (const RunRecord& r : db.Records()) finished[r.id] = r.status;
  std::vector<const SweepRun*> todo;
  o->total = static_cast<int>(runs.size());
  for (const SweepRun& r : runs) {
    const auto it = finished.find(r.id);
    if (it != finished.end() && (it->second == "ok" || !retry_failed)) {
      ++o->skipped;
      continue;
    }
    todo.push_back(&r);
  }
  return todo;
}

struct RunnerProgress {
  int done;
  std::size_t todo;
  int failed;
  std::size_t running;
  double eta_s;
};

// A finished run's line (its metrics or why it failed), and on a terminal the bar under it.
void LogRun(const Sweep& sweep, const SweepRun& r, const RunRecord& rec, double wall,
            const RunnerProgress& p, std::FILE* log) {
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
  const bool tty = isatty(fileno(log));
  if (tty) std::fprintf(log, "\r\033[K");  // over the bar
  std::fprintf(log, "[%d/%zu] %s %sseed=%llu: %s %.1f s%s  (%d failed, %zu running, ETA %s)\n",
               p.done, p.todo, r.id.c_str(), params.c_str(),
               static_cast<unsigned long long>(r.seed), rec.status.c_str(), wall, what.c_str(),
               p.failed, p.running, Minutes(p.eta_s).c_str());
  if (tty && static_cast<std::size_t>(p.done) < p.todo) {
    // A bar under the lines on a terminal: done, failed, running, ETA.
    const int width = 30, filled = static_cast<int>(width * p.done / static_cast<double>(p.todo));
    std::fprintf(log, "sweep [%s%s] %d/%zu done, %d failed, %zu running, ETA %s",
                 std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(), p.done,
                 p.todo, p.failed, p.running, Minutes(p.eta_s).c_str());
  }
  std::fflush(log);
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

  SweepOutcome o;
  const std::vector<SweepRun> runs = ExpandSweep(sweep);
  const std::vector<const SweepRun*> todo = ToRun(runs, db, opt.retry_failed, &o);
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
      LogRun(sweep, r, rec, wall, RunnerProgress{done, todo.size(), o.failed, running.size(), eta},
             opt.log);
    }
  }
  // Curves and summaries over everything the database holds for this sweep.
  const Curves curves = ComputeCurves(sweep, db.Records());
  db.ReplaceCurves(curves.points, curves.summaries);
  o.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return o;
}

}  // namespace sylva::eval
