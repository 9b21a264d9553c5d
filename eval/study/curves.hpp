#pragma once
// Robustness curves and their summaries from a sweep's records.
//
// A level axis is an axis whose labels are all numbers (a perturbation severity); for each level
// axis and each variant (the other axes' "name=label" joined by ',', "all" when there are none)
// every metric gets a curve over the levels: mean and 95 % interval (Student's t) over the seeds.
// A failed run counts as success = 0 and has no other metric. Summaries per level axis and
// variant:
//   auc_success    area under success rate vs level, over the level range (1: never fails;
//                  the success rate itself with one level)
//   eth3d_auc      ETH3D's SLAM-benchmark score: the area under "share of runs with ATE <= tau"
//                  for tau from 0 to the sweep's success threshold, over that threshold (1: every
//                  run exact)
//   first_failure  the lowest level at which a run did not succeed (+inf: none failed)
//   ce:<metric>    Robo3D's corruption error against the baseline variant: sum over levels of
//                  the variant's mean error over the baseline's (1: as good; lower is better);
//                  error metrics (ATE, RPE, latency) only, and only along level axes the
//                  baseline does not name
//   rr:<metric>    Robo3D's relative robustness for an error: the clean level's (lowest) mean
//                  over the mean of the other levels (1: no degradation; lower: degrades)
//   resilience, throughput   means of the runs' P-Eq. 12 and P-Eq. 13 figures (metrics.json)

#include <optional>
#include <string>
#include <vector>

#include "eval/study/results_db.hpp"
#include "eval/study/sweep.hpp"

namespace sylva::eval {

struct Curves {
  std::vector<CurvePoint> points;
  std::vector<CurveSummary> summaries;
};

// Mean and the half width of its 95 % interval (Student's t over n - 1 degrees of freedom; 0
// for one value).
std::pair<double, double> MeanInterval(const std::vector<double>& values);

// The metrics that get ce: and rr: (lower is better): ATE, RPE, latency.
bool IsErrorMetric(const std::string& metric);
// Whether an axis's labels are all numbers (then its levels go to `levels`).
bool IsLevelAxis(const SweepAxis& axis, std::vector<double>* levels = nullptr);
// The variant of a run's parameters (axis -> label, in axis order) on level axis `level_axis`.
std::string VariantOf(const Sweep& sweep,
                      const std::vector<std::pair<std::string, std::string>>& params,
                      std::size_t level_axis);

// `records`: the sweep's runs (others are ignored).
Curves ComputeCurves(const Sweep& sweep, const std::vector<RunRecord>& records);

// The value of a summary or of a curve point; absent when there is none.
std::optional<double> FindSummary(const Curves& c, const std::string& level_axis,
                                  const std::string& variant, const std::string& name);
std::optional<double> FindPoint(const Curves& c, const std::string& metric,
                                const std::string& level_axis, const std::string& variant,
                                double level_value);

}  // namespace sylva::eval
