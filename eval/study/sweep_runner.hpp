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

// Slurm (a cluster's scheduler, not ours): `sylva sweep FILE --slurm` writes
// OUT/slurm/sweep.sbatch, a job array with one task per grid point; task i runs that point's
// seeds (`sylva sweep FILE --out OUT --task i`), each run into its folder and its record into
// OUT/records/<id>.json (no shared database on a cluster file system); `sylva sweep --merge OUT`
// then builds OUT/results.sqlite from the records, one transaction each, and the curves.
struct SlurmOptions {
  std::string partition;  // empty: the cluster's default
  std::string time_limit = "02:00:00";
  int cpus_per_task = 1;
  std::string memory = "2G";
};
// Returns the script's path. `sweep_file` is the sweep's path as the tasks will read it.
std::string WriteSlurmScript(const Sweep& sweep, const std::string& sweep_file,
                             const std::string& out, const std::string& sylva,
                             const SlurmOptions& options);
int GridPoints(const Sweep& sweep);
// Runs grid point `task`'s runs that have no record yet. Returns the number that failed. Throws
// ConfigError when OUT/slurm was written for another sweep.
int RunSlurmTask(const Sweep& sweep, const std::string& out, int task, const std::string& sylva);
// OUT/records/*.json -> OUT/results.sqlite (+ curves). The sweep file is the one --slurm wrote
// down in OUT/slurm/sweep_file when `sweep_file` is empty.
SweepOutcome MergeRecords(const std::string& out, const std::string& sweep_file = "");

// One line per run: id, status (done / failed / to run) and parameters.
void ListSweep(const Sweep& sweep, const std::string& out, std::FILE* to);

// The sweep's fingerprint: base scenario and fixed overrides (axes may grow between resumes).
std::string SweepFingerprint(const Sweep& sweep);

}  // namespace sylva::eval
