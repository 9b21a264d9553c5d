#include "eval/study/run_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <vector>

#include "eval/config/config_error.hpp"
#include "eval/study/sweep_runner.hpp"

namespace sylva::eval {
namespace {

namespace fs = std::filesystem;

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

}  // namespace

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

}  // namespace sylva::eval
