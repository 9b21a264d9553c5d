#pragma once
// The sweep runner: each run of a sweep is a separate `sylva run` process (its own folder
// DIR/runs/<id>, its stderr in DIR/runs/<id>/stderr.log), at most `jobs` at a time. A finished
// run, good or failed, is one committed transaction in DIR/results.sqlite; a run that is
// already there is skipped, so running the same command again resumes. Children die with the
// runner (PR_SET_PDEATHSIG), and an unfinished run's folder is cleared before it is run again:
// a sweep killed at any moment and restarted loses nothing and duplicates nothing.

#include <cstdio>
#include <string>

#include "eval/study/sweep.hpp"

namespace sylva::eval {

struct SweepOptions {
  std::string out;  // the sweep folder
  int jobs = 1;
  bool retry_failed = false;  // run failed runs again (otherwise they count as finished)
  std::string sylva;          // the executable for the runs (default: this process's)
  std::FILE* log = stderr;    // progress lines; null: silent
};

struct SweepOutcome {
  int total = 0, skipped = 0, ok = 0, failed = 0;
  double wall_s = 0;
  double run_wall_s = 0;  // the runs' own wall time, summed (this invocation's runs)
};

// Throws ConfigError when the folder holds another sweep's results (another base or set),
// DbError when the database cannot be written.
SweepOutcome RunSweep(const Sweep& sweep, const SweepOptions& options);

// One line per run: id, status (done / failed / to run) and parameters.
void ListSweep(const Sweep& sweep, const std::string& out, std::FILE* to);

// The sweep's fingerprint: base scenario and fixed overrides (axes may grow between resumes).
std::string SweepFingerprint(const Sweep& sweep);

}  // namespace sylva::eval
