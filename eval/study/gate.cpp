#include "eval/study/gate.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "eval/config/config_error.hpp"

namespace sylva::eval {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Fail(const std::string& file, const YAML::Node& at, const std::string& key, const std::string& msg) {
  const int line = at.Mark().line >= 0 ? at.Mark().line + 1 : 0;
  throw ConfigError(file + (line > 0 ? ":" + std::to_string(line) : "") + ": " + key + ": " + msg);
}

std::string Text(const std::string& file, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) Fail(file, n, key, "expected a single value");
  return n.Scalar();
}

double Number(const std::string& file, const YAML::Node& n, const std::string& key) {
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    Fail(file, n, key, "expected a number");
  }
  if (!std::isfinite(v)) Fail(file, n, key, "expected a finite number");
  return v;
}

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // Control characters are not allowed in XML 1.0 (tab, newline, return are).
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') out += ' ';
        else out += c;
    }
  }
  return out;
}

// Empty when the sweep computes the summary, else why not.
std::string SummaryProblem(const std::string& name, const Sweep& sweep) {
  static const std::set<std::string> plain = {"auc_success", "eth3d_auc", "first_failure", "resilience", "throughput"};
  if (plain.count(name)) return "";
  const bool ce = name.rfind("ce:", 0) == 0, rr = name.rfind("rr:", 0) == 0;
  if (!ce && !rr)
    return "unknown summary '" + name + "' (auc_success, eth3d_auc, first_failure, resilience, throughput, "
           "ce:<metric>, rr:<metric>)";
  const std::string m = name.substr(3);
  if (std::find(sweep.metrics.begin(), sweep.metrics.end(), m) == sweep.metrics.end())
    return "the sweep does not collect '" + m + "' (add it to its metrics)";
  if (!IsErrorMetric(m)) return name.substr(0, 2) + " is computed for error metrics only (ATE, RPE, latency), not " + m;
  if (ce && sweep.baseline.empty()) return "ce needs the sweep's baseline (baseline: {axis: label})";
  return "";
}

}  // namespace

Gate LoadGate(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot read the gate file");
  std::stringstream ss;
  ss << in.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(ss.str());
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw ConfigError(path + ": a gate is a map of keys (name, sweep, criteria)");
  CheckDuplicateKeys(root, path, "");
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (k != "name" && k != "sweep" && k != "criteria") Fail(path, it->first, k, "unknown key (known here: criteria, name, sweep)");
  }
  Gate g;
  g.file = path;
  g.name = root["name"] ? Text(path, root["name"], "name") : fs::path(path).stem().string();
  if (!root["sweep"]) throw ConfigError(path + ": sweep: missing (the study to run)");
  const std::string sw = Text(path, root["sweep"], "sweep");
  g.sweep_file = fs::path(sw).is_absolute() ? sw : (fs::path(path).parent_path() / sw).lexically_normal().string();
  if (!fs::is_regular_file(g.sweep_file)) Fail(path, root["sweep"], "sweep", "no such sweep file: " + g.sweep_file);
  g.sweep = LoadSweep(g.sweep_file);

  std::vector<std::string> metrics = g.sweep.metrics;
  metrics.push_back("success");
  std::vector<std::size_t> level_axes;
  for (std::size_t a = 0; a < g.sweep.axes.size(); ++a) {
    if (IsLevelAxis(g.sweep.axes[a])) level_axes.push_back(a);
  }
  const auto runs = ExpandSweep(g.sweep);

  const YAML::Node cs = root["criteria"];
  if (!cs || !cs.IsSequence() || cs.size() == 0) throw ConfigError(path + ": criteria: expected a non-empty list");
  std::set<std::string> names;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const YAML::Node c = cs[i];
    const std::string where = "criteria[" + std::to_string(i) + "]";
    if (!c.IsMap()) Fail(path, c, where, "expected a map");
    static const std::set<std::string> keys = {"name", "summary", "metric", "level_axis", "variant", "level", "where", "min", "max"};
    for (auto it = c.begin(); it != c.end(); ++it) {
      if (!keys.count(it->first.Scalar()))
        Fail(path, it->first, where + "." + it->first.Scalar(),
             "unknown key (known here: level, level_axis, max, metric, min, name, summary, variant, where)");
    }
    GateCriterion k;
    k.line = c.Mark().line + 1;
    if (c["summary"]) k.summary = Text(path, c["summary"], where + ".summary");
    if (c["metric"]) k.metric = Text(path, c["metric"], where + ".metric");
    if (k.summary.empty() == k.metric.empty()) Fail(path, c, where, "give either summary or metric");
    if (!k.summary.empty()) {
      if (const std::string why = SummaryProblem(k.summary, g.sweep); !why.empty()) Fail(path, c["summary"], where + ".summary", why);
      if (c["level"]) Fail(path, c["level"], where + ".level", "a summary covers every level: no level with summary");
    }
    if (!k.metric.empty() && std::find(metrics.begin(), metrics.end(), k.metric) == metrics.end())
      Fail(path, c["metric"], where + ".metric", "the sweep does not collect '" + k.metric + "' (add it to its metrics)");
    if (c["min"]) k.min = Number(path, c["min"], where + ".min");
    if (c["max"]) k.max = Number(path, c["max"], where + ".max");
    if (!k.min && !k.max) Fail(path, c, where, "give min, max or both");
    if (c["level"]) k.level = Number(path, c["level"], where + ".level");
    if (c["variant"]) k.variant = Text(path, c["variant"], where + ".variant");
    const bool on_curve = !k.summary.empty() || k.level;
    if (on_curve) {
      if (c["where"]) Fail(path, c["where"], where + ".where", "only for means (a metric without a level)");
      std::size_t L = 0;
      if (c["level_axis"]) {
        k.level_axis = Text(path, c["level_axis"], where + ".level_axis");
        const auto it = std::find_if(level_axes.begin(), level_axes.end(),
                                     [&](std::size_t a) { return g.sweep.axes[a].name == k.level_axis; });
        if (it == level_axes.end()) Fail(path, c["level_axis"], where + ".level_axis", "not a numeric axis of the sweep");
        L = *it;
      } else if (level_axes.size() == 1) {
        L = level_axes[0];
        k.level_axis = g.sweep.axes[L].name;
      } else {
        Fail(path, c, where + ".level_axis",
             level_axes.empty() ? "the sweep has no numeric axis for curves" : "the sweep has several numeric axes: name one");
      }
      std::set<std::string> variants;
      for (const auto& r : runs) variants.insert(VariantOf(g.sweep, r.params, L));
      if (!variants.count(k.variant)) {
        std::string list;
        for (const auto& v : variants) list += (list.empty() ? "" : ", ") + v;
        Fail(path, c["variant"] ? c["variant"] : c, where + ".variant", "no variant '" + k.variant + "' (there are: " + list + ")");
      }
      if (k.level) {
        std::vector<double> levels;
        IsLevelAxis(g.sweep.axes[L], &levels);
        if (std::none_of(levels.begin(), levels.end(), [&](double l) { return std::abs(l - *k.level) <= 1e-9 * std::max(1.0, std::abs(l)); }))
          Fail(path, c["level"], where + ".level", "axis " + k.level_axis + " has no level " + Fmt(*k.level));
      }
    } else {
      if (c["level_axis"] || c["variant"]) Fail(path, c, where, "level_axis and variant go with a summary or a level");
      if (const YAML::Node w = c["where"]) {
        if (!w.IsMap()) Fail(path, w, where + ".where", "expected a map of axis names to labels");
        for (auto it = w.begin(); it != w.end(); ++it) {
          const std::string axis = it->first.Scalar(), label = Text(path, it->second, where + ".where." + axis);
          const auto ax = std::find_if(g.sweep.axes.begin(), g.sweep.axes.end(), [&](const SweepAxis& a) { return a.name == axis; });
          if (ax == g.sweep.axes.end()) Fail(path, it->first, where + ".where." + axis, "no axis is named " + axis);
          if (std::find(ax->labels.begin(), ax->labels.end(), label) == ax->labels.end())
            Fail(path, it->second, where + ".where." + axis, "axis " + axis + " has no step labelled '" + label + "'");
          k.where.emplace_back(axis, label);
        }
      }
    }
    k.name = c["name"] ? Text(path, c["name"], where + ".name") : k.summary + k.metric;
    if (!names.insert(k.name).second) Fail(path, c, where + ".name", "two criteria are named '" + k.name + "'");
    g.criteria.push_back(std::move(k));
  }
  return g;
}

std::vector<CriterionResult> EvaluateGate(const Gate& gate, const std::vector<RunRecord>& records, const Curves& curves) {
  std::map<std::string, const RunRecord*> by_id;
  for (const auto& r : records) by_id[r.id] = &r;
  const auto runs = ExpandSweep(gate.sweep);
  std::vector<CriterionResult> out;
  for (const GateCriterion& k : gate.criteria) {
    CriterionResult res;
    res.name = k.name;
    std::string what;
    if (!k.summary.empty()) {
      res.value = FindSummary(curves, k.level_axis, k.variant, k.summary);
      what = k.summary + " (" + k.level_axis + ", " + k.variant + ")";
    } else if (k.level) {
      res.value = FindPoint(curves, k.metric, k.level_axis, k.variant, *k.level);
      what = k.metric + " at " + k.level_axis + "=" + Fmt(*k.level) + " (" + k.variant + ", mean over seeds)";
    } else {
      std::vector<double> values;
      for (const auto& r : runs) {
        bool match = true;
        for (const auto& [axis, label] : k.where) {
          for (const auto& [a, l] : r.params) match = match && (a != axis || l == label);
        }
        const auto it = by_id.find(r.id);
        if (!match || it == by_id.end()) continue;
        if (k.metric == "success") {
          const auto s = it->second->metrics.find("success");
          values.push_back(it->second->status == "ok" && s != it->second->metrics.end() ? s->second : 0.0);
        } else if (it->second->status == "ok") {
          const auto m = it->second->metrics.find(k.metric);
          if (m != it->second->metrics.end() && std::isfinite(m->second)) values.push_back(m->second);
        }
      }
      if (!values.empty()) res.value = MeanInterval(values).first;
      std::string filter;
      for (const auto& [a, l] : k.where) filter += (filter.empty() ? " where " : ", ") + a + "=" + l;
      what = k.metric + " (mean over " + std::to_string(values.size()) + " runs" + filter + ")";
    }
    if (!res.value) {
      res.passed = false;
      res.message = what + ": no value (no finished run gives it)";
    } else {
      const double v = *res.value;
      res.passed = (!k.min || v >= *k.min) && (!k.max || v <= *k.max);
      std::string bounds;
      if (k.min) bounds += (v >= *k.min ? " >= min " : " < min ") + Fmt(*k.min);
      if (k.max) bounds += std::string(bounds.empty() ? "" : ",") + (v <= *k.max ? " <= max " : " > max ") + Fmt(*k.max);
      res.message = what + " = " + Fmt(v) + bounds;
    }
    out.push_back(res);
  }
  return out;
}

std::string GateJUnit(const Gate& gate, const std::vector<CriterionResult>& results, double seconds) {
  int failures = 0;
  for (const auto& r : results) failures += r.passed ? 0 : 1;
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x << "<testsuites name=\"sylva gate\" tests=\"" << results.size() << "\" failures=\"" << failures << "\" time=\""
    << Fmt(seconds) << "\">\n";
  x << "  <testsuite name=\"" << XmlEscape(gate.name) << "\" tests=\"" << results.size() << "\" failures=\"" << failures
    << "\" errors=\"0\" skipped=\"0\" time=\"" << Fmt(seconds) << "\">\n";
  x << "    <properties>\n      <property name=\"gate\" value=\"" << XmlEscape(gate.file) << "\"/>\n"
    << "      <property name=\"sweep\" value=\"" << XmlEscape(gate.sweep_file) << "\"/>\n    </properties>\n";
  for (const auto& r : results) {
    x << "    <testcase classname=\"" << XmlEscape("gate." + gate.name) << "\" name=\"" << XmlEscape(r.name) << "\" time=\"0\">\n";
    if (!r.passed) x << "      <failure message=\"" << XmlEscape(r.message) << "\" type=\"threshold\">" << XmlEscape(r.message) << "</failure>\n";
    x << "      <system-out>" << XmlEscape(r.message) << "</system-out>\n";
    x << "    </testcase>\n";
  }
  x << "  </testsuite>\n</testsuites>\n";
  return x.str();
}

}  // namespace sylva::eval
