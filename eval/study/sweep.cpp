#include "eval/study/sweep.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "eval/config/config_error.hpp"
#include "eval/config/yaml_document.hpp"
#include "eval/scenario/scenario.hpp"

namespace sylva::eval {
namespace {

namespace fs = std::filesystem;

bool ValidKeyPath(const std::string& k) {
  if (k.empty() || k.front() == '.' || k.back() == '.' || k.find("..") != std::string::npos)
    return false;
  return std::all_of(k.begin(), k.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.';
  });
}
std::uint64_t Fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  // splitmix64's finaliser: ids of neighbouring parameters differ in every digit.
  h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
  h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
  return h ^ (h >> 31);
}

}  // namespace

const std::vector<std::string>& KnownMetrics() {
  static const std::vector<std::string> names = {"ate_rmse_m",       "ate_rot_rmse_deg",
                                                 "rpe_trans_pct",    "diverged",
                                                 "degenerate_scans", "unregistered_scans",
                                                 "keyframes",        "scans",
                                                 "loop_closures",    "latency_ms_median",
                                                 "latency_ms_p95",   "latency_ms_max",
                                                 "peak_rss_mb",      "realtime_factor",
                                                 "resilience",       "throughput",
                                                 "success",          "wall_s"};
  return names;
}

std::string RunId(std::vector<std::string> axis_overrides, std::uint64_t seed) {
  std::sort(axis_overrides.begin(), axis_overrides.end());
  std::string canonical;
  for (const auto& o : axis_overrides) canonical += o + "\n";
  canonical += "seed=" + std::to_string(seed);
  char buf[20];
  std::snprintf(buf, sizeof buf, "r%016llx", static_cast<unsigned long long>(Fnv1a(canonical)));
  return buf;
}

namespace {

// name: the file's stem unless given; it becomes a folder and a Slurm job name.
std::string ReadName(const YamlDocument& doc) {
  const YAML::Node n = doc.root()["name"];
  const std::string name = n ? doc.Text(n, "name") : fs::path(doc.file()).stem().string();
  const bool ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
  if (!ok) {
    throw ConfigError(doc.file() + (n ? ":" + std::to_string(n.Mark().line + 1) : "") +
                      ": name: '" + name + "': letters, digits, '.', '_' and '-' only");
  }
  return name;
}

// set: dotted scenario keys to values, as "key=value" overrides.
std::vector<std::string> ReadSet(const YamlDocument& doc) {
  std::vector<std::string> out;
  const YAML::Node set = doc.root()["set"];
  if (!set) return out;
  if (!set.IsMap()) doc.Fail(set, "set", "expected a map of dotted scenario keys to values");
  for (auto it = set.begin(); it != set.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (!ValidKeyPath(k)) doc.Fail(it->first, "set." + k, "not a dotted key path");
    if (k == "seed") doc.Fail(it->first, "set.seed", "seeds come from the sweep's `seeds`");
    out.push_back(k + "=" + doc.Text(it->second, "set." + k));
  }
  return out;
}

// An axis's keys and values: `key` and `values`, or `zip` (keys to equal-length lists).
void ReadAxisValues(const YamlDocument& doc, const YAML::Node& a, const std::string& where,
                    SweepAxis* ax) {
  if (a["key"]) {
    if (a["zip"]) doc.Fail(a["zip"], where + ".zip", "an axis has either key and values, or zip");
    ax->keys = {doc.Text(a["key"], where + ".key")};
    if (!a["values"]) doc.Fail(a, where + ".values", "missing (the values of " + ax->keys[0] + ")");
    ax->values = {doc.TextList(a["values"], where + ".values")};
    ax->name = ax->keys[0];
  } else if (const YAML::Node z = a["zip"]) {
    if (!z.IsMap() || z.size() == 0)
      doc.Fail(z, where + ".zip", "expected a map of dotted keys to equal-length lists");
    if (a["values"])
      doc.Fail(a["values"], where + ".values", "a zipped axis has its values under zip");
    for (auto it = z.begin(); it != z.end(); ++it) {
      ax->keys.push_back(it->first.Scalar());
      ax->values.push_back(doc.TextList(it->second, where + ".zip." + ax->keys.back()));
      if (ax->values.back().size() != ax->values.front().size())
        doc.Fail(it->second, where + ".zip." + ax->keys.back(),
                 "has " + std::to_string(ax->values.back().size()) + " values, the first key " +
                     std::to_string(ax->values.front().size()));
    }
    if (!a["name"]) doc.Fail(a, where + ".name", "a zipped axis needs a name");
  } else {
    doc.Fail(a, where, "expected key and values, or zip");
  }
  if (a["name"]) ax->name = doc.Text(a["name"], where + ".name");
}

// An axis's labels: given (one per step, distinct), or its values joined.
void ReadAxisLabels(const YamlDocument& doc, const YAML::Node& a, const std::string& where,
                    SweepAxis* ax) {
  const std::size_t steps = ax->values.front().size();
  {
    // Two steps with the same values would be one run under two labels.
    std::set<std::string> tuples;
    for (std::size_t st = 0; st < steps; ++st) {
      std::string t;
      for (std::size_t k = 0; k < ax->keys.size(); ++k)
        t += ax->keys[k] + "=" + ax->values[k][st] + "\n";
      if (!tuples.insert(t).second)
        doc.Fail(a, where, "step " + std::to_string(st + 1) + " repeats an earlier step's values");
    }
  }
  if (const YAML::Node l = a["labels"]) {
    ax->labels = doc.TextList(l, where + ".labels");
    if (ax->labels.size() != steps)
      doc.Fail(l, where + ".labels",
               "has " + std::to_string(ax->labels.size()) + " labels for " + std::to_string(steps) +
                   " values");
    if (std::set<std::string>(ax->labels.begin(), ax->labels.end()).size() != steps)
      doc.Fail(l, where + ".labels", "labels repeat");
    return;
  }
  for (std::size_t st = 0; st < steps; ++st) {
    std::string label;
    for (std::size_t k = 0; k < ax->keys.size(); ++k) label += (k ? "," : "") + ax->values[k][st];
    ax->labels.push_back(label);
  }
  if (std::set<std::string>(ax->labels.begin(), ax->labels.end()).size() != steps)
    doc.Fail(a, where, "values repeat");
}

// axes: each a key and its values or zipped keys, no key twice, none in `set`.
std::vector<SweepAxis> ReadAxes(const YamlDocument& doc, const std::vector<std::string>& set) {
  std::vector<SweepAxis> axes;
  const YAML::Node list = doc.root()["axes"];
  if (list && !list.IsSequence()) doc.Fail(list, "axes", "expected a list of axes");
  std::set<std::string> names, keys;
  for (std::size_t i = 0; list && i < list.size(); ++i) {
    const YAML::Node a = list[i];
    const std::string where = "axes[" + std::to_string(i) + "]";
    if (!a.IsMap()) doc.Fail(a, where, "expected a map (key and values, or zip)");
    doc.CheckKeys(a, where, {"name", "key", "values", "zip", "labels"});
    SweepAxis ax;
    ax.line = a.Mark().line + 1;
    ReadAxisValues(doc, a, where, &ax);
    for (const auto& k : ax.keys) {
      if (!ValidKeyPath(k)) doc.Fail(a, where, "'" + k + "' is not a dotted key path");
      if (std::any_of(set.begin(), set.end(),
                      [&](const std::string& o) { return o.rfind(k + "=", 0) == 0; }))
        doc.Fail(a, where, "key " + k + " is in set too (the axis would override it)");
      if (k == "seed") doc.Fail(a, where, "seeds come from the sweep's `seeds`, not an axis");
      if (!keys.insert(k).second) doc.Fail(a, where, "key " + k + " is on two axes");
    }
    if (!names.insert(ax.name).second)
      doc.Fail(a, where + ".name", "two axes are named " + ax.name);
    ReadAxisLabels(doc, a, where, &ax);
    axes.push_back(std::move(ax));
  }
  return axes;
}

// seeds: a count (1..n) or a list of distinct non-negative integers; 1 when absent.
std::vector<std::uint64_t> ReadSeeds(const YamlDocument& doc) {
  const YAML::Node s = doc.root()["seeds"];
  if (!s) return {1};
  std::vector<std::uint64_t> seeds;
  if (s.IsScalar()) {
    int n = 0;
    try {
      n = s.as<int>();
    } catch (const YAML::Exception&) {
      doc.Fail(s, "seeds", "expected a count or a list of seeds");
    }
    if (n < 1 || n > 10000) doc.Fail(s, "seeds", "a count must be 1 to 10000");
    for (int k = 1; k <= n; ++k) seeds.push_back(static_cast<std::uint64_t>(k));
    return seeds;
  }
  if (!s.IsSequence() || s.size() == 0)
    doc.Fail(s, "seeds", "expected a count or a non-empty list of seeds");
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::string key = "seeds[" + std::to_string(i) + "]", t = doc.Text(s[i], key);
    if (t.empty() || t.size() > 19 ||
        !std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; }))
      doc.Fail(s[i], key, "expected a non-negative integer below 10^19, got '" + t + "'");
    seeds.push_back(std::stoull(t));
  }
  if (std::set<std::uint64_t>(seeds.begin(), seeds.end()).size() != seeds.size())
    doc.Fail(s, "seeds", "seeds repeat");
  return seeds;
}

// metrics: known top-level names or dotted paths below est_scans, est_keyframes, back_end.
std::vector<std::string> ReadMetrics(const YamlDocument& doc) {
  const YAML::Node m = doc.root()["metrics"];
  if (!m) return {"ate_rmse_m", "ate_rot_rmse_deg", "rpe_trans_pct", "diverged", "success"};
  const std::vector<std::string> list = doc.TextList(m, "metrics");
  const auto& known = KnownMetrics();
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string& name = list[i];
    const bool nested = (name.rfind("est_scans.", 0) == 0 || name.rfind("est_keyframes.", 0) == 0 ||
                         name.rfind("back_end.", 0) == 0) &&
                        ValidKeyPath(name);
    if (nested || std::find(known.begin(), known.end(), name) != known.end()) continue;
    std::string list_text;
    for (const auto& k : known) list_text += (list_text.empty() ? "" : ", ") + k;
    doc.Fail(m[i], "metrics[" + std::to_string(i) + "]",
             "unknown metric '" + name + "' (known: " + list_text +
                 ", or est_scans./est_keyframes./back_end. paths)");
  }
  return list;
}

// success: {ate_max_m}.
double ReadSuccessAte(const YamlDocument& doc, double ate_max_m) {
  const YAML::Node s = doc.root()["success"];
  if (!s) return ate_max_m;
  if (!s.IsMap()) doc.Fail(s, "success", "expected a map (ate_max_m)");
  doc.CheckKeys(s, "success", {"ate_max_m"});
  if (const YAML::Node a = s["ate_max_m"]) {
    ate_max_m = doc.Number(a, "success.ate_max_m");
    if (!(ate_max_m > 0)) doc.Fail(a, "success.ate_max_m", "must be a positive number");
  }
  return ate_max_m;
}

// baseline: axis names to one of their labels.
std::vector<std::pair<std::string, std::string>> ReadBaseline(const YamlDocument& doc,
                                                              const std::vector<SweepAxis>& axes) {
  std::vector<std::pair<std::string, std::string>> out;
  const YAML::Node b = doc.root()["baseline"];
  if (!b) return out;
  if (!b.IsMap() || b.size() == 0)
    doc.Fail(b, "baseline", "expected a map of axis names to labels");
  for (auto it = b.begin(); it != b.end(); ++it) {
    const std::string axis = it->first.Scalar(), key = "baseline." + axis;
    const std::string label = doc.Text(it->second, key);
    const auto ax =
        std::find_if(axes.begin(), axes.end(), [&](const SweepAxis& a) { return a.name == axis; });
    if (ax == axes.end()) doc.Fail(it->first, key, "no axis is named " + axis);
    if (std::find(ax->labels.begin(), ax->labels.end(), label) == ax->labels.end())
      doc.Fail(it->second, key, "axis " + axis + " has no step labelled '" + label + "'");
    out.emplace_back(axis, label);
  }
  return out;
}

// Every run's scenario must resolve: an axis key or value the scenario rejects is the sweep's
// error, named at the axis (or at `set`, or at the base).
void CheckRunsResolve(const YamlDocument& doc, const Sweep& sw) {
  std::size_t grid = 1;
  for (const auto& ax : sw.axes) grid *= ax.steps();
  if (grid * sw.seeds.size() > 100000)
    throw ConfigError(doc.file() + ": " + std::to_string(grid * sw.seeds.size()) +
                      " runs: a sweep has at most 100000");
  const std::vector<SweepRun> all = ExpandSweep(sw);
  for (std::size_t r = 0; r < all.size(); r += sw.seeds.size()) {  // the seed changes nothing here
    try {
      LoadScenario(sw.base, all[r].overrides);
    } catch (const ConfigError& e) {
      // Which part of the sweep set the offending key: the message starts with "--set key=...".
      const std::string msg = e.what();
      std::string where = "base";
      int line = 0;
      for (std::size_t a = 0; a < sw.axes.size(); ++a) {
        for (const auto& k : sw.axes[a].keys) {
          if (msg.rfind("--set " + k + "=", 0) == 0)
            where = "axes[" + std::to_string(a) + "] (" + k + ")", line = sw.axes[a].line;
        }
      }
      for (const auto& o : sw.set) {
        if (msg.rfind("--set " + o.substr(0, o.find('=')) + "=", 0) == 0 && where == "base")
          where = "set." + o.substr(0, o.find('='));
      }
      if (where.rfind("set.", 0) == 0) {
        const YAML::Node n = doc.root()["set"][where.substr(4)];
        if (n) line = n.Mark().line + 1;
      }
      throw ConfigError(doc.file() + (line > 0 ? ":" + std::to_string(line) : "") + ": " + where +
                        ": " + msg);
    }
  }
}

Sweep ReadSweep(const YamlDocument& doc, const std::string& base_dir) {
  doc.ExpectMap("a sweep", "name, base, axes, seeds, metrics");
  doc.CheckDuplicateKeys(doc.root(), "");
  doc.CheckKeys(doc.root(), "",
                {"name", "base", "set", "axes", "seeds", "metrics", "success", "baseline"});
  Sweep sw;
  sw.file = doc.file();
  sw.name = ReadName(doc);
  const YAML::Node base = doc.root()["base"];
  if (!base) throw ConfigError(doc.file() + ": base: missing (the base scenario file)");
  const std::string b = doc.Text(base, "base");
  sw.base = fs::path(b).is_absolute() ? b : (fs::path(base_dir) / b).lexically_normal().string();
  if (!fs::is_regular_file(sw.base)) doc.Fail(base, "base", "no such scenario file: " + sw.base);
  sw.set = ReadSet(doc);
  sw.axes = ReadAxes(doc, sw.set);
  sw.seeds = ReadSeeds(doc);
  sw.metrics = ReadMetrics(doc);
  sw.success_ate_max_m = ReadSuccessAte(doc, sw.success_ate_max_m);
  sw.baseline = ReadBaseline(doc, sw.axes);
  CheckRunsResolve(doc, sw);
  return sw;
}

}  // namespace

Sweep ParseSweep(const std::string& yaml_text, const std::string& source_name,
                 const std::string& base_dir) {
  return ReadSweep(YamlDocument::Parse(yaml_text, source_name), base_dir);
}

Sweep LoadSweep(const std::string& path) {
  return ReadSweep(YamlDocument::Load(path, "sweep file"), fs::path(path).parent_path().string());
}

std::vector<SweepRun> ExpandSweep(const Sweep& sweep) {
  std::vector<SweepRun> runs;
  std::vector<std::size_t> step(sweep.axes.size(), 0);
  while (true) {
    for (const std::uint64_t seed : sweep.seeds) {
      SweepRun r;
      r.seed = seed;
      r.steps = step;
      std::vector<std::string> axis_overrides;
      for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
        const SweepAxis& ax = sweep.axes[a];
        r.params.emplace_back(ax.name, ax.labels[step[a]]);
        for (std::size_t k = 0; k < ax.keys.size(); ++k)
          axis_overrides.push_back(ax.keys[k] + "=" + ax.values[k][step[a]]);
      }
      r.id = RunId(axis_overrides, seed);
      r.overrides = sweep.set;
      r.overrides.insert(r.overrides.end(), axis_overrides.begin(), axis_overrides.end());
      r.overrides.push_back("seed=" + std::to_string(seed));
      runs.push_back(std::move(r));
    }
    // Next grid point: the last axis fastest.
    std::size_t a = sweep.axes.size();
    while (a > 0) {
      --a;
      if (++step[a] < sweep.axes[a].steps()) break;
      step[a] = 0;
      if (a == 0) return runs;
    }
    if (sweep.axes.empty()) return runs;
  }
}

}  // namespace sylva::eval
