#pragma once
// Sweeps on a cluster through Slurm job arrays (no scheduler of ours).

#include <string>

#include "eval/study/sweep.hpp"
#include "eval/study/sweep_runner.hpp"

namespace sylva::eval {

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

}  // namespace sylva::eval
