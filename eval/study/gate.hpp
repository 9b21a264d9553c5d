#pragma once
// Gates (gates/*.yaml): thresholds on a study's metrics and curve summaries, for CI.
//
//   name: ci
//   sweep: ../sweeps/ci-quick.yaml          # the study (relative to the gate file)
//   criteria:
//     - name: noise robustness              # a curve summary (eval/study/curves.hpp)
//       summary: auc_success
//       level_axis: perturb.noise.range_noise_pct   # default: the sweep's only level axis
//       variant: all                        # default: all (the sweep has no other axis)
//       min: 0.5
//     - name: ATE at 10 % noise             # a curve point: the mean over seeds at a level
//       metric: ate_rmse_m
//       level: 10
//       max: 0.3
//     - name: mean ATE, full stack          # no level: the mean over the (matching) runs
//       metric: ate_rmse_m
//       where: {stack: full}
//       max: 0.2
//
// `sylva gate FILE --junit out.xml` runs (or resumes) the study, evaluates every criterion,
// writes JUnit XML (one test case per criterion, the measured value in its message) and exits
// 1 when a criterion fails.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "eval/study/curves.hpp"
#include "eval/study/sweep.hpp"

namespace sylva::eval {

struct GateCriterion {
  std::string name;
  std::string summary;  // a summary name, or
  std::string metric;   // a metric (curve point with a level, else a mean)
  std::string level_axis, variant = "all";
  std::optional<double> level;
  std::vector<std::pair<std::string, std::string>> where;  // axis -> label filter (means)
  std::optional<double> min, max;
  int line = 0;
};

struct Gate {
  std::string name, file;
  std::string sweep_file;  // resolved
  Sweep sweep;
  std::vector<GateCriterion> criteria;
};

struct CriterionResult {
  std::string name;
  std::optional<double> value;
  bool passed = false;
  std::string message;  // "auc_success (perturb.noise..., all) = 0.83 >= min 0.5"
};

// Reads and checks a gate file and its sweep; throws ConfigError naming file, line and key.
Gate LoadGate(const std::string& path);

std::vector<CriterionResult> EvaluateGate(const Gate& gate, const std::vector<RunRecord>& records,
                                          const Curves& curves);

// JUnit XML: a testsuite named after the gate, one testcase per criterion (failure element with
// the message when it failed), the values in system-out.
std::string GateJUnit(const Gate& gate, const std::vector<CriterionResult>& results,
                      double seconds);

}  // namespace sylva::eval
