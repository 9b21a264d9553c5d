#pragma once
// Sweep files (sweeps/*.yaml): a base scenario, axes over any dotted scenario key, seeds
// and the metrics to collect, expanded into runs with stable ids.
//
//   name: noise-quick
//   base: ../scenarios/under_canopy_loop.yaml   # relative to the sweep file
//   set: {duration_s: 60}                       # overrides every run gets
//   axes:                                       # a grid: every combination, first axis slowest
//     - key: perturb.noise.range_noise_pct      # one key ...
//       values: [0, 10, 20, 30]
//     - name: stack                             # ... or keys that move together (zipped),
//       zip:                                    #     with a label per step
//         system.back_end.enabled: [true, false]
//       labels: [full, no_graph]
//   seeds: [1, 2, 3]                            # or a count: 3 means 1, 2, 3
//   metrics: [ate_rmse_m, rpe_trans_pct]        # metrics.json leaves, dotted below the top
//   success: {ate_max_m: 1.0}                   # success = not diverged and ATE under this
//   baseline: {stack: full}                     # reference variant for corruption errors
//
// Everything is checked before anything runs: every run's scenario is resolved with its
// overrides, and an error names the sweep file, the line and the key.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace sylva::eval {

struct SweepAxis {
  std::string name;                              // the key for a one-key axis
  std::vector<std::string> keys;                 // one, or the zipped keys
  std::vector<std::vector<std::string>> values;  // values[k][step], YAML scalars as text
  std::vector<std::string> labels;               // one per step
  int line = 0;                                  // in the sweep file
  std::size_t steps() const { return labels.size(); }
};

struct Sweep {
  std::string name;
  std::string file;              // the sweep file as given
  std::string base;              // the base scenario's path (resolved)
  std::vector<std::string> set;  // "key=value" for every run
  std::vector<SweepAxis> axes;
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> metrics;
  double success_ate_max_m = 1.0;
  // The reference variant for corruption errors (eval/study/curves.hpp): axis name -> label.
  std::vector<std::pair<std::string, std::string>> baseline;
};

struct SweepRun {
  std::string id;  // stable: from the parameters and the seed
  std::uint64_t seed = 1;
  std::vector<std::size_t> steps;                           // the step of each axis
  std::vector<std::pair<std::string, std::string>> params;  // axis name -> label
  std::vector<std::string> overrides;  // sweep.set, then the axes' keys, then the seed
};

// Reads and checks a sweep file (and every run it expands to); throws ConfigError naming the
// file, line and key.
Sweep LoadSweep(const std::string& path);
Sweep ParseSweep(const std::string& yaml_text, const std::string& source_name,
                 const std::string& base_dir);

// The runs: the grid of the axes times the seeds, seeds fastest.
std::vector<SweepRun> ExpandSweep(const Sweep& sweep);

// "r" + 16 hex digits of a 64-bit hash (FNV-1a, then mixed) of the sorted key=value overrides of
// the axes and the seed: the same parameters give the same id in any sweep file and any order of
// axes.
std::string RunId(std::vector<std::string> axis_overrides, std::uint64_t seed);

// Top-level metrics of metrics.json a sweep may name (nested ones below est_scans,
// est_keyframes and back_end as dotted paths), plus the runner's own: success, wall_s.
const std::vector<std::string>& KnownMetrics();

}  // namespace sylva::eval
