#pragma once
// The `sylva` subcommands. Each returns the process exit code: 0 success, 2 bad input.

#include <string>
#include <vector>

namespace sylva::eval::cli {

struct RunArgs {
  std::string scenario;                // empty: the built-in default
  std::string out;                     // empty: runs/<scenario name>
  std::vector<std::string> overrides;  // --set key.path=value
  bool quiet = false;
  bool report = true;  // write OUT/report/index.html
};
int Run(const RunArgs& args);

struct SceneArgs {
  std::string stand = "mixed_broadleaf";
  std::string size = "100x100";  // WxH in metres
  std::string seed = "1";        // parsed strictly (no wrap-around of negative values)
  std::string out;
  std::vector<std::string> overrides;  // --set scene.params.KEY=value
};
int Scene(const SceneArgs& args);

struct ExportArgs {
  std::string scenario;  // empty: the built-in default
  std::string out;       // required
  std::vector<std::string> overrides;
  bool quiet = false;
  int threads = 2;
};
int Export(const ExportArgs& args);

struct ScoreArgs {
  std::string gt, est;        // TUM files
  std::string align = "se3";  // se3, sim3, yaw, none
  std::vector<double> deltas = {10, 20, 50};
  double max_dt_s = 0.01;
  std::string json;  // also write the score here (optional)
};
int Score(const ScoreArgs& args);

struct SlamArgs {
  std::string dataset;  // a folder as `sylva export` writes it
  std::string out;
  std::vector<std::string> overrides;  // --set system.key.path=value (the stack's keys only)
  bool quiet = false;
};
int Slam(const SlamArgs& args);

struct SweepArgs {
  std::string file;  // the sweep YAML
  std::string out;   // empty: sweeps/<sweep name>
  int jobs = 1;
  bool dry_run = false;  // list the runs and stop
  bool retry_failed = false;
  bool quiet = false;
  bool report = true;  // write OUT/report/index.html
  bool slurm = false;  // write OUT/slurm/sweep.sbatch instead of running
  std::string slurm_partition, slurm_time = "02:00:00";
  int task = -1;      // run one grid point (a Slurm array task)
  std::string merge;  // build DIR/results.sqlite from DIR/records
};
// Exit code 0 when every run finished (failed runs included: they are results), 2 for bad input.
int Sweep(const SweepArgs& args);

struct GateArgs {
  std::string file;   // the gate YAML
  std::string junit;  // JUnit XML to write (optional)
  std::string out;    // the study's folder; empty: sweeps/<sweep name>
  int jobs = 1;
  bool quiet = false;
  bool report = true;
};
// Exit code 0 when every criterion passes, 1 when one fails, 2 for bad input.
int Gate(const GateArgs& args);

// Creates an output folder; throws ConfigError naming it when that is impossible.
void MakeOutputDir(const std::string& dir);

}  // namespace sylva::eval::cli
