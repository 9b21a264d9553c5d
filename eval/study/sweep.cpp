#include "eval/study/sweep.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "eval/config/config_error.hpp"
#include "eval/scenario/scenario.hpp"

namespace sylva::eval {
namespace {

namespace fs = std::filesystem;

struct Source {
  std::string file;
  [[noreturn]] void Fail(const YAML::Node& at, const std::string& key, const std::string& message) const {
    const int line = at.Mark().line >= 0 ? at.Mark().line + 1 : 0;
    throw ConfigError(file + (line > 0 ? ":" + std::to_string(line) : "") + ": " + key + ": " + message);
  }
};

std::string ScalarText(const Source& src, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) src.Fail(n, key, "expected a single value (number, true/false or text)");
  return n.Scalar();
}

std::vector<std::string> ScalarList(const Source& src, const YAML::Node& n, const std::string& key) {
  if (!n.IsSequence() || n.size() == 0) src.Fail(n, key, "expected a non-empty list of values");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(ScalarText(src, n[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

void CheckKeys(const Source& src, const YAML::Node& map, const std::string& where, const std::set<std::string>& known) {
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (known.count(k)) continue;
    std::string list;
    for (const auto& x : known) list += (list.empty() ? "" : ", ") + x;
    src.Fail(it->first, where.empty() ? k : where + "." + k, "unknown key (known here: " + list + ")");
  }
}

}  // namespace

void CheckDuplicateKeys(const YAML::Node& n, const std::string& file, const std::string& where) {
  if (n.IsMap()) {
    std::set<std::string> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string k = it->first.Scalar(), path = where.empty() ? k : where + "." + k;
      if (!seen.insert(k).second)
        throw ConfigError(file + ":" + std::to_string(it->first.Mark().line + 1) + ": " + path + ": duplicate key");
      CheckDuplicateKeys(it->second, file, path);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) CheckDuplicateKeys(n[i], file, where + "[" + std::to_string(i) + "]");
  }
}

namespace {

bool ValidKeyPath(const std::string& k) {
  if (k.empty() || k.front() == '.' || k.back() == '.' || k.find("..") != std::string::npos) return false;
  return std::all_of(k.begin(), k.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; });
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
  static const std::vector<std::string> names = {
      "ate_rmse_m", "ate_rot_rmse_deg", "rpe_trans_pct", "diverged", "degenerate_scans", "unregistered_scans",
      "keyframes", "scans", "loop_closures", "latency_ms_median", "latency_ms_p95", "latency_ms_max", "peak_rss_mb",
      "realtime_factor", "resilience", "throughput", "success", "wall_s"};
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

Sweep ParseSweep(const std::string& yaml_text, const std::string& source_name, const std::string& base_dir) {
  Source src{source_name};
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw ConfigError(source_name + ": a sweep is a map of keys (name, base, axes, seeds, metrics)");
  CheckDuplicateKeys(root, source_name, "");
  CheckKeys(src, root, "", {"name", "base", "set", "axes", "seeds", "metrics", "success", "baseline"});
  Sweep sw;
  sw.file = source_name;
  sw.name = root["name"] ? ScalarText(src, root["name"], "name") : fs::path(source_name).stem().string();
  // The name becomes a folder and a Slurm job name.
  if (sw.name.empty() || !std::all_of(sw.name.begin(), sw.name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
      }))
    throw ConfigError(source_name + (root["name"] ? ":" + std::to_string(root["name"].Mark().line + 1) : "") +
                      ": name: '" + sw.name + "': letters, digits, '.', '_' and '-' only");
  if (!root["base"]) throw ConfigError(source_name + ": base: missing (the base scenario file)");
  const std::string base = ScalarText(src, root["base"], "base");
  sw.base = fs::path(base).is_absolute() ? base : (fs::path(base_dir) / base).lexically_normal().string();
  if (!fs::is_regular_file(sw.base)) src.Fail(root["base"], "base", "no such scenario file: " + sw.base);

  if (const YAML::Node set = root["set"]) {
    if (!set.IsMap()) src.Fail(set, "set", "expected a map of dotted scenario keys to values");
    for (auto it = set.begin(); it != set.end(); ++it) {
      const std::string k = it->first.Scalar();
      if (!ValidKeyPath(k)) src.Fail(it->first, "set." + k, "not a dotted key path");
      if (k == "seed") src.Fail(it->first, "set.seed", "seeds come from the sweep's `seeds`");
      sw.set.push_back(k + "=" + ScalarText(src, it->second, "set." + k));
    }
  }

  const YAML::Node axes = root["axes"];
  if (axes && !axes.IsSequence()) src.Fail(axes, "axes", "expected a list of axes");
  std::set<std::string> names, keys;
  for (std::size_t i = 0; axes && i < axes.size(); ++i) {
    const YAML::Node a = axes[i];
    const std::string where = "axes[" + std::to_string(i) + "]";
    if (!a.IsMap()) src.Fail(a, where, "expected a map (key and values, or zip)");
    CheckKeys(src, a, where, {"name", "key", "values", "zip", "labels"});
    SweepAxis ax;
    ax.line = a.Mark().line + 1;
    if (a["key"]) {
      if (a["zip"]) src.Fail(a["zip"], where + ".zip", "an axis has either key and values, or zip");
      ax.keys = {ScalarText(src, a["key"], where + ".key")};
      if (!a["values"]) src.Fail(a, where + ".values", "missing (the values of " + ax.keys[0] + ")");
      ax.values = {ScalarList(src, a["values"], where + ".values")};
      ax.name = ax.keys[0];
    } else if (const YAML::Node z = a["zip"]) {
      if (!z.IsMap() || z.size() == 0) src.Fail(z, where + ".zip", "expected a map of dotted keys to equal-length lists");
      if (a["values"]) src.Fail(a["values"], where + ".values", "a zipped axis has its values under zip");
      for (auto it = z.begin(); it != z.end(); ++it) {
        ax.keys.push_back(it->first.Scalar());
        ax.values.push_back(ScalarList(src, it->second, where + ".zip." + ax.keys.back()));
        if (ax.values.back().size() != ax.values.front().size())
          src.Fail(it->second, where + ".zip." + ax.keys.back(),
                   "has " + std::to_string(ax.values.back().size()) + " values, the first key " +
                       std::to_string(ax.values.front().size()));
      }
      if (!a["name"]) src.Fail(a, where + ".name", "a zipped axis needs a name");
    } else {
      src.Fail(a, where, "expected key and values, or zip");
    }
    if (a["name"]) ax.name = ScalarText(src, a["name"], where + ".name");
    for (const auto& k : ax.keys) {
      if (!ValidKeyPath(k)) src.Fail(a, where, "'" + k + "' is not a dotted key path");
      if (std::any_of(sw.set.begin(), sw.set.end(), [&](const std::string& o) { return o.rfind(k + "=", 0) == 0; }))
        src.Fail(a, where, "key " + k + " is in set too (the axis would override it)");
      if (k == "seed") src.Fail(a, where, "seeds come from the sweep's `seeds`, not an axis");
      if (!keys.insert(k).second) src.Fail(a, where, "key " + k + " is on two axes");
    }
    if (!names.insert(ax.name).second) src.Fail(a, where + ".name", "two axes are named " + ax.name);
    const std::size_t steps = ax.values.front().size();
    {
      // Two steps with the same values would be one run under two labels.
      std::set<std::string> tuples;
      for (std::size_t st = 0; st < steps; ++st) {
        std::string t;
        for (std::size_t k = 0; k < ax.keys.size(); ++k) t += ax.keys[k] + "=" + ax.values[k][st] + "\n";
        if (!tuples.insert(t).second) src.Fail(a, where, "step " + std::to_string(st + 1) + " repeats an earlier step's values");
      }
    }
    if (const YAML::Node l = a["labels"]) {
      ax.labels = ScalarList(src, l, where + ".labels");
      if (ax.labels.size() != steps)
        src.Fail(l, where + ".labels", "has " + std::to_string(ax.labels.size()) + " labels for " + std::to_string(steps) + " values");
      if (std::set<std::string>(ax.labels.begin(), ax.labels.end()).size() != steps) src.Fail(l, where + ".labels", "labels repeat");
    } else {
      for (std::size_t s = 0; s < steps; ++s) {
        std::string label;
        for (std::size_t k = 0; k < ax.keys.size(); ++k) label += (k ? "," : "") + ax.values[k][s];
        ax.labels.push_back(label);
      }
      if (std::set<std::string>(ax.labels.begin(), ax.labels.end()).size() != steps) src.Fail(a, where, "values repeat");
    }
    sw.axes.push_back(std::move(ax));
  }

  if (const YAML::Node s = root["seeds"]) {
    if (s.IsScalar()) {
      int n = 0;
      try {
        n = s.as<int>();
      } catch (const YAML::Exception&) {
        src.Fail(s, "seeds", "expected a count or a list of seeds");
      }
      if (n < 1 || n > 10000) src.Fail(s, "seeds", "a count must be 1 to 10000");
      for (int k = 1; k <= n; ++k) sw.seeds.push_back(static_cast<std::uint64_t>(k));
    } else if (s.IsSequence() && s.size() > 0) {
      for (std::size_t i = 0; i < s.size(); ++i) {
        const std::string t = ScalarText(src, s[i], "seeds[" + std::to_string(i) + "]");
        if (t.empty() || t.size() > 19 || !std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; }))
          src.Fail(s[i], "seeds[" + std::to_string(i) + "]", "expected a non-negative integer below 10^19, got '" + t + "'");
        sw.seeds.push_back(std::stoull(t));
      }
      if (std::set<std::uint64_t>(sw.seeds.begin(), sw.seeds.end()).size() != sw.seeds.size()) src.Fail(s, "seeds", "seeds repeat");
    } else {
      src.Fail(s, "seeds", "expected a count or a non-empty list of seeds");
    }
  } else {
    sw.seeds = {1};
  }

  if (const YAML::Node m = root["metrics"]) {
    const auto list = ScalarList(src, m, "metrics");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string& name = list[i];
      const auto& known = KnownMetrics();
      const bool nested = (name.rfind("est_scans.", 0) == 0 || name.rfind("est_keyframes.", 0) == 0 ||
                           name.rfind("back_end.", 0) == 0) && ValidKeyPath(name);
      if (!nested && std::find(known.begin(), known.end(), name) == known.end()) {
        std::string list_text;
        for (const auto& k : known) list_text += (list_text.empty() ? "" : ", ") + k;
        src.Fail(m[i], "metrics[" + std::to_string(i) + "]",
                 "unknown metric '" + name + "' (known: " + list_text + ", or est_scans./est_keyframes./back_end. paths)");
      }
      sw.metrics.push_back(name);
    }
  } else {
    sw.metrics = {"ate_rmse_m", "ate_rot_rmse_deg", "rpe_trans_pct", "diverged", "success"};
  }

  if (const YAML::Node s = root["success"]) {
    if (!s.IsMap()) src.Fail(s, "success", "expected a map (ate_max_m)");
    CheckKeys(src, s, "success", {"ate_max_m"});
    if (const YAML::Node a = s["ate_max_m"]) {
      try {
        sw.success_ate_max_m = a.as<double>();
      } catch (const YAML::Exception&) {
        src.Fail(a, "success.ate_max_m", "expected a number");
      }
      if (!(sw.success_ate_max_m > 0 && std::isfinite(sw.success_ate_max_m))) src.Fail(a, "success.ate_max_m", "must be a positive number");
    }
  }

  if (const YAML::Node b = root["baseline"]) {
    if (!b.IsMap() || b.size() == 0) src.Fail(b, "baseline", "expected a map of axis names to labels");
    for (auto it = b.begin(); it != b.end(); ++it) {
      const std::string axis = it->first.Scalar(), key = "baseline." + axis;
      const std::string label = ScalarText(src, it->second, key);
      const auto ax = std::find_if(sw.axes.begin(), sw.axes.end(), [&](const SweepAxis& a) { return a.name == axis; });
      if (ax == sw.axes.end()) src.Fail(it->first, key, "no axis is named " + axis);
      if (std::find(ax->labels.begin(), ax->labels.end(), label) == ax->labels.end())
        src.Fail(it->second, key, "axis " + axis + " has no step labelled '" + label + "'");
      sw.baseline.emplace_back(axis, label);
    }
  }

  // Every run's scenario must resolve: an axis key or value the scenario rejects is the sweep's
  // error, named at the axis.
  std::size_t grid = 1;
  for (const auto& ax : sw.axes) grid *= ax.steps();
  if (grid * sw.seeds.size() > 100000)
    throw ConfigError(source_name + ": " + std::to_string(grid * sw.seeds.size()) + " runs: a sweep has at most 100000");
  const std::vector<SweepRun> all = ExpandSweep(sw);
  for (std::size_t r = 0; r < all.size(); r += sw.seeds.size()) {  // the seed changes nothing here
    const SweepRun& run = all[r];
    try {
      LoadScenario(sw.base, run.overrides);
    } catch (const ConfigError& e) {
      // Which part of the sweep set the offending key: the message starts with "--set key=...".
      const std::string msg = e.what();
      std::string where = "base";
      int line = 0;
      for (std::size_t a = 0; a < sw.axes.size(); ++a) {
        for (const auto& k : sw.axes[a].keys) {
          if (msg.rfind("--set " + k + "=", 0) == 0) where = "axes[" + std::to_string(a) + "] (" + k + ")", line = sw.axes[a].line;
        }
      }
      for (const auto& o : sw.set) {
        if (msg.rfind("--set " + o.substr(0, o.find('=')) + "=", 0) == 0 && where == "base") where = "set." + o.substr(0, o.find('='));
      }
      if (where.rfind("set.", 0) == 0) {
        const YAML::Node n = root["set"][where.substr(4)];
        if (n) line = n.Mark().line + 1;
      }
      throw ConfigError(source_name + (line > 0 ? ":" + std::to_string(line) : "") + ": " + where + ": " + msg);
    }
  }
  return sw;
}

Sweep LoadSweep(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot read the sweep file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseSweep(ss.str(), path, fs::path(path).parent_path().string());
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
        for (std::size_t k = 0; k < ax.keys.size(); ++k) axis_overrides.push_back(ax.keys[k] + "=" + ax.values[k][step[a]]);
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
