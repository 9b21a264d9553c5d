#include "eval/study/gate.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "eval/config/config_error.hpp"
#include "eval/config/yaml_document.hpp"

namespace sylva::eval {
namespace {

namespace fs = std::filesystem;

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // Control characters are not allowed in XML 1.0 (tab, newline, return are).
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r')
          out += ' ';
        else
          out += c;
    }
  }
  return out;
}

// Empty when the sweep computes the summary, else why not.
std::string SummaryProblem(const std::string& name, const Sweep& sweep) {
  static const std::set<std::string> plain = {"auc_success", "eth3d_auc", "first_failure",
                                              "resilience", "throughput"};
  if (plain.count(name)) return "";
  const bool ce = name.rfind("ce:", 0) == 0, rr = name.rfind("rr:", 0) == 0;
  if (!ce && !rr)
    return "unknown summary '" + name +
           "' (auc_success, eth3d_auc, first_failure, resilience, throughput, "
           "ce:<metric>, rr:<metric>)";
  const std::string m = name.substr(3);
  if (std::find(sweep.metrics.begin(), sweep.metrics.end(), m) == sweep.metrics.end())
    return "the sweep does not collect '" + m + "' (add it to its metrics)";
  if (!IsErrorMetric(m))
    return name.substr(0, 2) + " is computed for error metrics only (ATE, RPE, latency), not " + m;
  if (ce && sweep.baseline.empty())
    return "ce needs the sweep's baseline (baseline: {axis: label})";
  return "";
}

}  // namespace

namespace {

// A criterion on a curve (a summary, or a metric at a level): its level axis, variant and level.
void ReadCurveCriterion(const YamlDocument& doc, const YAML::Node& c, const std::string& where,
                        const Gate& g, const std::vector<std::size_t>& level_axes,
                        const std::vector<SweepRun>& runs, GateCriterion* k) {
  if (c["where"])
    doc.Fail(c["where"], where + ".where", "only for means (a metric without a level)");
  std::size_t L = 0;
  if (c["level_axis"]) {
    k->level_axis = doc.Text(c["level_axis"], where + ".level_axis");
    const auto it = std::find_if(level_axes.begin(), level_axes.end(), [&](std::size_t a) {
      return g.sweep.axes[a].name == k->level_axis;
    });
    if (it == level_axes.end())
      doc.Fail(c["level_axis"], where + ".level_axis", "not a numeric axis of the sweep");
    L = *it;
  } else if (level_axes.size() == 1) {
    L = level_axes[0];
    k->level_axis = g.sweep.axes[L].name;
  } else {
    doc.Fail(c, where + ".level_axis",
             level_axes.empty() ? "the sweep has no numeric axis for curves"
                                : "the sweep has several numeric axes: name one");
  }
  std::set<std::string> variants;
  for (const auto& r : runs) variants.insert(VariantOf(g.sweep, r.params, L));
  if (!variants.count(k->variant)) {
    std::string list;
    for (const auto& v : variants) list += (list.empty() ? "" : ", ") + v;
    doc.Fail(c["variant"] ? c["variant"] : c, where + ".variant",
             "no variant '" + k->variant + "' (there are: " + list + ")");
  }
  if (k->level) {
    std::vector<double> levels;
    IsLevelAxis(g.sweep.axes[L], &levels);
    if (std::none_of(levels.begin(), levels.end(), [&](double l) {
          return std::abs(l - *k->level) <= 1e-9 * std::max(1.0, std::abs(l));
        }))
      doc.Fail(c["level"], where + ".level",
               "axis " + k->level_axis + " has no level " + Fmt(*k->level));
  }
}

// A criterion on a mean over runs: the runs it takes (`where`: axis names to labels).
void ReadMeanCriterion(const YamlDocument& doc, const YAML::Node& c, const std::string& where,
                       const Gate& g, GateCriterion* k) {
  if (c["level_axis"] || c["variant"])
    doc.Fail(c, where, "level_axis and variant go with a summary or a level");
  const YAML::Node w = c["where"];
  if (!w) return;
  if (!w.IsMap()) doc.Fail(w, where + ".where", "expected a map of axis names to labels");
  for (auto it = w.begin(); it != w.end(); ++it) {
    const std::string axis = it->first.Scalar(),
                      label = doc.Text(it->second, where + ".where." + axis);
    const auto ax = std::find_if(g.sweep.axes.begin(), g.sweep.axes.end(),
                                 [&](const SweepAxis& a) { return a.name == axis; });
    if (ax == g.sweep.axes.end())
      doc.Fail(it->first, where + ".where." + axis, "no axis is named " + axis);
    if (std::find(ax->labels.begin(), ax->labels.end(), label) == ax->labels.end())
      doc.Fail(it->second, where + ".where." + axis,
               "axis " + axis + " has no step labelled '" + label + "'");
    k->where.emplace_back(axis, label);
  }
}

GateCriterion ReadCriterion(const YamlDocument& doc, const YAML::Node& c, const std::string& where,
                            const Gate& g, const std::vector<std::size_t>& level_axes,
                            const std::vector<SweepRun>& runs) {
  if (!c.IsMap()) doc.Fail(c, where, "expected a map");
  doc.CheckKeys(
      c, where,
      {"name", "summary", "metric", "level_axis", "variant", "level", "where", "min", "max"});
  GateCriterion k;
  k.line = c.Mark().line + 1;
  if (c["summary"]) k.summary = doc.Text(c["summary"], where + ".summary");
  if (c["metric"]) k.metric = doc.Text(c["metric"], where + ".metric");
  if (k.summary.empty() == k.metric.empty()) doc.Fail(c, where, "give either summary or metric");
  if (!k.summary.empty()) {
    if (const std::string why = SummaryProblem(k.summary, g.sweep); !why.empty())
      doc.Fail(c["summary"], where + ".summary", why);
    if (c["level"])
      doc.Fail(c["level"], where + ".level", "a summary covers every level: no level with summary");
  }
  std::vector<std::string> metrics = g.sweep.metrics;
  metrics.push_back("success");
  if (!k.metric.empty() && std::find(metrics.begin(), metrics.end(), k.metric) == metrics.end())
    doc.Fail(c["metric"], where + ".metric",
             "the sweep does not collect '" + k.metric + "' (add it to its metrics)");
  if (c["min"]) k.min = doc.Number(c["min"], where + ".min");
  if (c["max"]) k.max = doc.Number(c["max"], where + ".max");
  if (!k.min && !k.max) doc.Fail(c, where, "give min, max or both");
  if (c["level"]) k.level = doc.Number(c["level"], where + ".level");
  if (c["variant"]) k.variant = doc.Text(c["variant"], where + ".variant");
  if (!k.summary.empty() || k.level) {
    ReadCurveCriterion(doc, c, where, g, level_axes, runs, &k);
  } else {
    ReadMeanCriterion(doc, c, where, g, &k);
  }
  k.name = c["name"] ? doc.Text(c["name"], where + ".name") : k.summary + k.metric;
  return k;
}

}  // namespace

Gate LoadGate(const std::string& path) {
  const YamlDocument doc = YamlDocument::Load(path, "gate file");
  const YAML::Node& root = doc.root();
  doc.ExpectMap("a gate", "name, sweep, criteria");
  doc.CheckDuplicateKeys(root, "");
  doc.CheckKeys(root, "", {"name", "sweep", "criteria"});
  Gate g;
  g.file = path;
  g.name = root["name"] ? doc.Text(root["name"], "name") : fs::path(path).stem().string();
  if (!root["sweep"]) throw ConfigError(path + ": sweep: missing (the study to run)");
  const std::string sw = doc.Text(root["sweep"], "sweep");
  g.sweep_file = fs::path(sw).is_absolute()
                     ? sw
                     : (fs::path(path).parent_path() / sw).lexically_normal().string();
  if (!fs::is_regular_file(g.sweep_file))
    doc.Fail(root["sweep"], "sweep", "no such sweep file: " + g.sweep_file);
  g.sweep = LoadSweep(g.sweep_file);

  std::vector<std::size_t> level_axes;
  for (std::size_t a = 0; a < g.sweep.axes.size(); ++a) {
    if (IsLevelAxis(g.sweep.axes[a])) level_axes.push_back(a);
  }
  const std::vector<SweepRun> runs = ExpandSweep(g.sweep);
  const YAML::Node cs = root["criteria"];
  if (!cs || !cs.IsSequence() || cs.size() == 0)
    throw ConfigError(path + ": criteria: expected a non-empty list");
  std::set<std::string> names;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const std::string where = "criteria[" + std::to_string(i) + "]";
    GateCriterion k = ReadCriterion(doc, cs[i], where, g, level_axes, runs);
    if (!names.insert(k.name).second)
      doc.Fail(cs[i], where + ".name", "two criteria are named '" + k.name + "'");
    g.criteria.push_back(std::move(k));
  }
  return g;
}

std::vector<CriterionResult> EvaluateGate(const Gate& gate, const std::vector<RunRecord>& records,
                                          const Curves& curves) {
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
      what = k.metric + " at " + k.level_axis + "=" + Fmt(*k.level) + " (" + k.variant +
             ", mean over seeds)";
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
          values.push_back(it->second->status == "ok" && s != it->second->metrics.end() ? s->second
                                                                                        : 0.0);
        } else if (it->second->status == "ok") {
          const auto m = it->second->metrics.find(k.metric);
          if (m != it->second->metrics.end() && std::isfinite(m->second))
            values.push_back(m->second);
        }
      }
      if (!values.empty()) res.value = MeanInterval(values).first;
      std::string filter;
      for (const auto& [a, l] : k.where)
        filter += (filter.empty() ? " where " : ", ") + a + "=" + l;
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
      if (k.max)
        bounds += std::string(bounds.empty() ? "" : ",") + (v <= *k.max ? " <= max " : " > max ") +
                  Fmt(*k.max);
      res.message = what + " = " + Fmt(v) + bounds;
    }
    out.push_back(res);
  }
  return out;
}

std::string GateJUnit(const Gate& gate, const std::vector<CriterionResult>& results,
                      double seconds) {
  int failures = 0;
  for (const auto& r : results) failures += r.passed ? 0 : 1;
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x << "<testsuites name=\"sylva gate\" tests=\"" << results.size() << "\" failures=\"" << failures
    << "\" time=\"" << Fmt(seconds) << "\">\n";
  x << "  <testsuite name=\"" << XmlEscape(gate.name) << "\" tests=\"" << results.size()
    << "\" failures=\"" << failures << "\" errors=\"0\" skipped=\"0\" time=\"" << Fmt(seconds)
    << "\">\n";
  x << "    <properties>\n      <property name=\"gate\" value=\"" << XmlEscape(gate.file)
    << "\"/>\n"
    << "      <property name=\"sweep\" value=\"" << XmlEscape(gate.sweep_file)
    << "\"/>\n    </properties>\n";
  for (const auto& r : results) {
    x << "    <testcase classname=\"" << XmlEscape("gate." + gate.name) << "\" name=\""
      << XmlEscape(r.name) << "\" time=\"0\">\n";
    if (!r.passed)
      x << "      <failure message=\"" << XmlEscape(r.message) << "\" type=\"threshold\">"
        << XmlEscape(r.message) << "</failure>\n";
    x << "      <system-out>" << XmlEscape(r.message) << "</system-out>\n";
    x << "    </testcase>\n";
  }
  x << "  </testsuite>\n</testsuites>\n";
  return x.str();
}

}  // namespace sylva::eval
