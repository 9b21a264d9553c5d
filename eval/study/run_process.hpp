#pragma once
// One run of a sweep as a child process, what the local runner and a Slurm task share: `sylva
// run` started into its folder (cleared first) with the run's overrides, its output to the
// folder's stderr.log, killed with the runner; its record made from the wait status and what it
// wrote; and the claim that a results database belongs to a sweep.

#include <sys/types.h>

#include <filesystem>
#include <string>

#include "eval/study/results_db.hpp"
#include "eval/study/sweep.hpp"

namespace sylva::eval {

// The whole file (empty when it cannot be read).
std::string ReadFile(const std::filesystem::path& path);
// Now, as "YYYY-MM-DDThh:mm:ssZ".
std::string UtcNow();
// This program's path (for starting `sylva run`); "sylva" when unknown.
std::string SelfExe();

// Clears the run's folder OUT/runs/<id> and starts `exe run` there; throws DbError when it
// cannot fork.
pid_t StartRun(const Sweep& sweep, const SweepRun& run, const std::filesystem::path& out,
               const std::string& exe);
// The record of a finished run from its wait status, wall time and folder: ok with its metrics,
// or failed with the reason (the exit code or signal and the last line of its stderr).
RunRecord FinishRun(const Sweep& sweep, const SweepRun& run, const std::filesystem::path& out,
                    int status, double wall_s);

// Checks that the database belongs to this sweep, recording the sweep's identity in it the
// first time; throws ConfigError naming `out` when it holds another sweep's results.
void ClaimDatabase(ResultsDb& db, const Sweep& sweep, const std::string& out);

}  // namespace sylva::eval
