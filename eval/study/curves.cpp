#include "eval/study/curves.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <set>

namespace sylva::eval {
namespace {

bool Numeric(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(*v);
}

// Two-sided 95 % Student's t quantile for `dof` degrees of freedom.
double T95(int dof) {
  static const double table[] = {0,     12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365,
                                 2.306, 2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
                                 2.120, 2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069,
                                 2.064, 2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof <= 0) return 0;
  if (dof <= 30) return table[dof];
  return 1.96 + 2.4 / dof;  // approaches the normal quantile
}

double Trapezoid(const std::vector<double>& x, const std::vector<double>& y) {
  double a = 0;
  for (std::size_t i = 1; i < x.size(); ++i) a += 0.5 * (y[i] + y[i - 1]) * (x[i] - x[i - 1]);
  return a;
}

struct Cell {
  double level = 0;
  std::string label;
  std::vector<const RunRecord*> runs;  // the seeds' records (failed ones included)
};

double Success(const RunRecord& r) {
  if (r.status != "ok") return 0;
  const auto it = r.metrics.find("success");
  return it == r.metrics.end() ? 0 : it->second;
}

}  // namespace

std::pair<double, double> MeanInterval(const std::vector<double>& v) {
  if (v.empty()) return {std::numeric_limits<double>::quiet_NaN(), 0};
  double mean = 0;
  for (const double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  if (v.size() < 2) return {mean, 0};
  double ss = 0;
  for (const double x : v) ss += (x - mean) * (x - mean);
  const double sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
  return {mean,
          T95(static_cast<int>(v.size()) - 1) * sd / std::sqrt(static_cast<double>(v.size()))};
}

bool IsErrorMetric(const std::string& metric) {
  return metric == "ate_rmse_m" || metric == "ate_rot_rmse_deg" || metric == "rpe_trans_pct" ||
         metric.rfind("latency_ms", 0) == 0;
}

bool IsLevelAxis(const SweepAxis& axis, std::vector<double>* levels) {
  std::vector<double> v(axis.steps());
  for (std::size_t s = 0; s < axis.steps(); ++s) {
    if (!Numeric(axis.labels[s], &v[s])) return false;
  }
  if (levels) *levels = v;
  return true;
}

std::string VariantOf(const Sweep& sweep,
                      const std::vector<std::pair<std::string, std::string>>& params,
                      std::size_t level_axis) {
  std::string v;
  for (std::size_t a = 0; a < sweep.axes.size() && a < params.size(); ++a) {
    if (a == level_axis) continue;
    v += (v.empty() ? "" : ",") + sweep.axes[a].name + "=" + params[a].second;
  }
  return v.empty() ? std::string("all") : v;
}

namespace {

using CellsByStep = std::map<std::size_t, Cell>;
using Means =
    std::map<std::string,
             std::map<std::string, std::map<std::size_t, double>>>;  // variant, metric, step

// The recorded runs of the sweep by variant and step of level axis L; `baseline_of` gets each
// variant's baseline variant (the sweep's baseline labels on the other axes), when it has one.
std::map<std::string, CellsByStep> GroupCells(const Sweep& sweep, const std::vector<SweepRun>& runs,
                                              const std::map<std::string, const RunRecord*>& by_id,
                                              std::size_t L, const std::vector<double>& level_of,
                                              std::map<std::string, std::string>* baseline_of) {
  const SweepAxis& axis = sweep.axes[L];
  // A baseline on the level axis itself names no variant of this axis: no CE along it.
  const bool baseline_here = std::any_of(sweep.baseline.begin(), sweep.baseline.end(),
                                         [&](const auto& b) { return b.first != axis.name; });
  std::map<std::string, CellsByStep> cells;
  for (const SweepRun& r : runs) {
    const auto it = by_id.find(r.id);
    if (it == by_id.end()) continue;
    const std::string v = VariantOf(sweep, r.params, L);
    Cell& c = cells[v][r.steps[L]];
    c.level = level_of[r.steps[L]];
    c.label = axis.labels[r.steps[L]];
    c.runs.push_back(it->second);
    if (baseline_here) {
      auto params = r.params;
      for (auto& [axis_name, label] : params) {
        for (const auto& [base_axis, base_label] : sweep.baseline) {
          if (axis_name == base_axis && base_axis != axis.name) label = base_label;
        }
      }
      (*baseline_of)[v] = VariantOf(sweep, params, L);
    }
  }
  return cells;
}

// The curve points (mean and 95 % interval over the cell's runs) of every metric of a variant,
// into `out`; their means into `means`.
void AddPoints(const std::string& level_axis, const std::string& variant,
               const CellsByStep& by_step, const std::vector<std::string>& metrics, Curves* out,
               Means* means) {
  for (const std::string& m : metrics) {
    for (const auto& [step, cell] : by_step) {
      std::vector<double> values;
      for (const RunRecord* r : cell.runs) {
        if (m == "success") {
          values.push_back(Success(*r));
          continue;
        }
        if (r->status != "ok") continue;
        const auto mi = r->metrics.find(m);
        if (mi != r->metrics.end() && std::isfinite(mi->second)) values.push_back(mi->second);
      }
      if (values.empty()) continue;
      const auto [mean, half] = MeanInterval(values);
      CurvePoint p;
      p.metric = m, p.level_axis = level_axis, p.variant = variant, p.level = cell.label,
      p.level_value = cell.level;
      p.n = static_cast<int>(values.size());
      p.mean = mean, p.ci_low = mean - half, p.ci_high = mean + half;
      out->points.push_back(p);
      (*means)[variant][m][step] = mean;
    }
  }
}

// Success-rate AUC, ETH3D's AUC and the first failing level of a variant's runs.
void AddSuccessSummaries(
    const CellsByStep& by_step, double tau_max,
    const std::function<void(const std::string&, std::optional<double>)>& add) {
  std::vector<std::pair<double, double>> rate;  // level, success rate
  std::vector<double> ates;                     // every run; failed: infinite
  std::optional<double> first_failure;
  for (const auto& [step, cell] : by_step) {
    double ok = 0;
    for (const RunRecord* r : cell.runs) {
      const double s = Success(*r);
      ok += s;
      if (s == 0 && (!first_failure || cell.level < *first_failure)) first_failure = cell.level;
      const auto a = r->metrics.find("ate_rmse_m");
      ates.push_back(r->status == "ok" && a != r->metrics.end() && std::isfinite(a->second)
                         ? a->second
                         : std::numeric_limits<double>::infinity());
    }
    rate.emplace_back(cell.level, ok / static_cast<double>(cell.runs.size()));
  }
  std::sort(rate.begin(), rate.end());
  std::vector<double> xs, ys;
  for (const auto& [x, y] : rate) xs.push_back(x), ys.push_back(y);
  const double span = xs.back() - xs.front();
  add("auc_success", span > 0 ? Trapezoid(xs, ys) / span : ys.front());
  // ETH3D: share of runs with ATE under tau, integrated over tau in [0, threshold].
  const int steps = 200;
  std::vector<double> taus, shares;
  for (int k = 0; k <= steps; ++k) {
    const double tau = tau_max * k / steps;
    const auto n = std::count_if(ates.begin(), ates.end(), [&](double a) { return a <= tau; });
    taus.push_back(tau);
    shares.push_back(static_cast<double>(n) / static_cast<double>(ates.size()));
  }
  add("eth3d_auc", Trapezoid(taus, shares) / tau_max);
  // Nothing failed: no level fails, +inf (a gate's "min" then passes).
  add("first_failure", first_failure.value_or(std::numeric_limits<double>::infinity()));
}

// Robo3D's relative robustness and corruption error of each error metric of a variant.
void AddErrorSummaries(const std::string& variant, const std::vector<std::string>& metrics,
                       const std::vector<double>& level_of,
                       const std::map<std::string, std::string>& baseline_of, Means* means,
                       const std::function<void(const std::string&, std::optional<double>)>& add) {
  for (const std::string& m : metrics) {
    if (!IsErrorMetric(m)) continue;
    const auto& mine = (*means)[variant][m];
    // Relative robustness: clean (lowest level) over the mean of the others.
    if (mine.size() >= 2) {
      std::size_t clean = mine.begin()->first;
      for (const auto& [step, v] : mine) {
        if (level_of[step] < level_of[clean]) clean = step;
      }
      double others = 0;
      for (const auto& [step, v] : mine) others += step == clean ? 0 : v;
      others /= static_cast<double>(mine.size() - 1);
      add("rr:" + m, others > 0 ? std::optional<double>(mine.at(clean) / others) : std::nullopt);
    }
    // Corruption error against the baseline variant, on the levels both have.
    if (const auto b = baseline_of.find(variant);
        b != baseline_of.end() && means->count(b->second)) {
      const auto& base = (*means)[b->second][m];
      double num = 0, den = 0;
      for (const auto& [step, v] : mine) {
        if (const auto bi = base.find(step); bi != base.end()) num += v, den += bi->second;
      }
      if (den > 0) add("ce:" + m, num / den);
    }
  }
}

// The mean of a metric over a variant's finished runs, when any has it.
std::optional<double> MeanOfRuns(const CellsByStep& by_step, const std::string& metric) {
  std::vector<double> values;
  for (const auto& [step, cell] : by_step) {
    for (const RunRecord* r : cell.runs) {
      if (auto x = r->metrics.find(metric); r->status == "ok" && x != r->metrics.end())
        values.push_back(x->second);
    }
  }
  if (values.empty()) return std::nullopt;
  return MeanInterval(values).first;
}

}  // namespace

Curves ComputeCurves(const Sweep& sweep, const std::vector<RunRecord>& records) {
  Curves out;
  std::map<std::string, const RunRecord*> by_id;
  for (const RunRecord& r : records) by_id[r.id] = &r;
  const std::vector<SweepRun> runs = ExpandSweep(sweep);

  std::vector<std::string> metrics = sweep.metrics;
  if (std::find(metrics.begin(), metrics.end(), "success") == metrics.end())
    metrics.push_back("success");
  metrics.erase(std::remove(metrics.begin(), metrics.end(), "wall_s"), metrics.end());

  for (std::size_t L = 0; L < sweep.axes.size(); ++L) {
    const SweepAxis& axis = sweep.axes[L];
    std::vector<double> level_of;
    if (!IsLevelAxis(axis, &level_of)) continue;
    std::map<std::string, std::string> baseline_of;
    const std::map<std::string, CellsByStep> cells =
        GroupCells(sweep, runs, by_id, L, level_of, &baseline_of);
    // Mean per metric per level, for the curves and for CE against the baseline.
    Means means;
    for (const auto& [variant, by_step] : cells)
      AddPoints(axis.name, variant, by_step, metrics, &out, &means);
    for (const auto& [variant, by_step] : cells) {
      const auto add = [&, v = variant](const std::string& name, std::optional<double> value) {
        out.summaries.push_back({axis.name, v, name, value});
      };
      AddSuccessSummaries(by_step, sweep.success_ate_max_m, add);
      AddErrorSummaries(variant, metrics, level_of, baseline_of, &means, add);
      if (const auto r = MeanOfRuns(by_step, "resilience")) add("resilience", r);
      if (const auto t = MeanOfRuns(by_step, "throughput")) add("throughput", t);
    }
  }
  return out;
}

std::optional<double> FindSummary(const Curves& c, const std::string& level_axis,
                                  const std::string& variant, const std::string& name) {
  for (const auto& s : c.summaries) {
    if (s.level_axis == level_axis && s.variant == variant && s.name == name) return s.value;
  }
  return std::nullopt;
}

std::optional<double> FindPoint(const Curves& c, const std::string& metric,
                                const std::string& level_axis, const std::string& variant,
                                double level_value) {
  for (const auto& p : c.points) {
    if (p.metric == metric && p.level_axis == level_axis && p.variant == variant &&
        std::abs(p.level_value - level_value) <= 1e-9 * std::max(1.0, std::abs(level_value)))
      return p.mean;
  }
  return std::nullopt;
}

}  // namespace sylva::eval
