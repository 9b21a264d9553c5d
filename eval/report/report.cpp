#include "eval/report/report.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace sylva::eval {

std::string ReportScript() {
  if (const char* env = std::getenv("SYLVA_REPORT_SCRIPT"); env && *env) return env;
  return std::string(SYLVA_SOURCE_DIR) + "/eval/report/sylva_report.py";
}

std::string WriteReport(ReportKind kind, const std::string& dir) {
  const std::string script = ReportScript();
  if (!std::filesystem::is_regular_file(script)) return script + ": the report script is missing";
  // Debian's python3, which has python3-matplotlib (a python3 earlier on PATH may not).
  const std::string python =
      std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  int err[2];
  if (pipe(err) != 0) return "cannot start the report script (pipe)";
  const pid_t pid = fork();
  if (pid < 0) {
    close(err[0]);
    close(err[1]);
    return "cannot start the report script (fork)";
  }
  if (pid == 0) {
    const int null_fd = open("/dev/null", O_RDWR);
    dup2(null_fd, STDIN_FILENO);
    dup2(null_fd, STDOUT_FILENO);
    dup2(err[1], STDERR_FILENO);
    close(null_fd);
    close(err[0]);
    close(err[1]);
    const std::string mode = kind == ReportKind::kRun ? "run" : "sweep";
    std::vector<char*> argv = {const_cast<char*>(python.c_str()), const_cast<char*>(script.c_str()),
                               const_cast<char*>(mode.c_str()), const_cast<char*>(dir.c_str()),
                               nullptr};
    execvp(argv[0], argv.data());
    _exit(127);
  }
  close(err[1]);
  std::string text;
  char buf[4096];
  for (ssize_t n; (n = read(err[0], buf, sizeof buf)) > 0;)
    text.append(buf, static_cast<std::size_t>(n));
  close(err[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return "cannot wait for the report script";
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  // The last non-empty line: the script's one-line error.
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  const auto nl = text.find_last_of('\n');
  std::string last = nl == std::string::npos ? text : text.substr(nl + 1);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127 && last.empty())
    last = python + ": cannot be started";
  return last.empty() ? "the report script failed" : last;
}

}  // namespace sylva::eval
