#include "eval/config/yaml_config.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace sylva::eval {
namespace {

std::string Show(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "nothing";
}

}  // namespace

std::string ConfigSource::Shown(const std::string& key_path) const {
  const auto a = aliases_.find(key_path);
  return "--set " + (a == aliases_.end() ? key_path : a->second) + "=" + overrides_.at(key_path);
}

std::string ConfigSource::Locate(const std::string& key_path) const {
  if (auto it = overrides_.find(key_path); it != overrides_.end()) return Shown(key_path);
  // A map made by an override of one of its keys.
  for (const auto& [k, v] : overrides_) {
    if (k.rfind(key_path + ".", 0) == 0 && !lines_.count(key_path)) return Shown(k);
  }
  // A key inside an overridden subtree, or a key without its own line: the nearest parent.
  std::string p = key_path;
  while (true) {
    if (auto it = overrides_.find(p); it != overrides_.end()) return Shown(p);
    if (auto it = lines_.find(p); it != lines_.end())
      return file_ + ":" + std::to_string(it->second);
    const auto dot = p.find_last_of(".[");
    if (dot == std::string::npos) break;
    p = p.substr(0, dot);
  }
  return file_;
}

void ConfigSource::Fail(const std::string& key_path, const std::string& message) const {
  throw ConfigError(Locate(key_path) + ": " + key_path + ": " + message);
}

void ApplyOverride(const std::string& assignment, YAML::Node* root, ConfigSource* source,
                   const std::vector<std::string>& typed_lists) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set " + assignment + ": expected key.path=value");
  const std::string path = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + assignment + ": value is not valid YAML: " + e.msg);
  }
  std::vector<std::string> keys;
  std::stringstream ss(path);
  for (std::string k; std::getline(ss, k, '.');) {
    if (k.empty()) throw ConfigError("--set " + assignment + ": empty key in '" + path + "'");
    keys.push_back(k);
  }
  // yaml-cpp nodes are handles: walk by reassigning through a chain of copies.
  std::vector<YAML::Node> chain{*root};
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    YAML::Node next = chain.back()[keys[i]];
    if (next && next.IsSequence() && i + 2 < keys.size()) {
      // A list of typed items (perturb): the next key is an index or a type, the first item of
      // that type, appended when there is none (perturb.outliers.ratio=0.1).
      const std::string& which = keys[++i];
      std::size_t index = next.size();
      if (!which.empty() &&
          std::all_of(which.begin(), which.end(), [](char c) { return c >= '0' && c <= '9'; })) {
        index = which.size() > 9 ? next.size() + 1000000000 : std::stoul(which);
        if (index >= next.size())
          throw ConfigError("--set " + assignment + ": '" + keys[i - 1] + "' has " +
                            std::to_string(next.size()) + " items, no item " + which);
      } else {
        for (std::size_t k = 0; k < next.size() && index == next.size(); ++k) {
          const YAML::Node t = next[k].IsMap() ? next[k]["type"] : YAML::Node();
          if (t && t.IsScalar() && t.Scalar() == which) index = k;
        }
        if (index == next.size()) {
          YAML::Node fresh(YAML::NodeType::Map);
          fresh["type"] = which;
          next.push_back(fresh);
        }
      }
      if (!next[index].IsMap())
        throw ConfigError("--set " + assignment + ": item '" + which + "' is not a map of keys");
      // The parser names the item by its index: errors there point back at this override.
      std::string bracketed;
      for (std::size_t k = 0; k + 1 < i; ++k) bracketed += keys[k] + ".";
      bracketed += keys[i - 1] + "[" + std::to_string(index) + "]";
      for (std::size_t k = i + 1; k < keys.size(); ++k) bracketed += "." + keys[k];
      source->RecordOverride(bracketed, text, path);
      chain.push_back(next);
      chain.push_back(next[index]);
      continue;
    }
    if (!next && i + 2 < keys.size() &&
        std::find(typed_lists.begin(), typed_lists.end(), keys[i]) != typed_lists.end()) {
      // A typed list not there yet: start it.
      chain.back()[keys[i]] = YAML::Node(YAML::NodeType::Sequence);
      --i;
      continue;
    }
    if (next && !next.IsMap() && !next.IsNull())
      throw ConfigError("--set " + assignment + ": '" + keys[i] + "' is not a map of keys");
    if (!next || next.IsNull()) {
      chain.back()[keys[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[keys[i]];
    }
    chain.push_back(next);
  }
  chain.back()[keys.back()] = value;
  source->RecordOverride(path, text);
}

YamlIn::YamlIn(const YAML::Node& map, std::string path, ConfigSource* source)
    : map_(map), path_(std::move(path)), source_(source) {
  if (!map_.IsMap()) return;
  std::set<std::string> seen;
  for (auto it = map_.begin(); it != map_.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (!seen.insert(key).second) {
      throw ConfigError(source_->file() + ":" + std::to_string(it->first.Mark().line + 1) + ": " +
                        Join(key.c_str()) + ": duplicate key");
    }
    source_->RecordLine(Join(key.c_str()), it->first.Mark().line + 1);
  }
}

void YamlIn::Finish() const {
  if (!map_.IsMap()) return;
  for (auto it = map_.begin(); it != map_.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (taken_.count(key)) continue;
    std::string known;
    for (const auto& k : taken_) known += (known.empty() ? "" : ", ") + k;
    source_->Fail(Join(key.c_str()), "unknown key (known here: " + known + ")");
  }
}

YAML::Node YamlIn::Take(const char* key) {
  taken_.insert(key);
  if (!map_.IsMap()) return YAML::Node();
  const YAML::Node n = map_[key];
  if (n && n.IsNull()) Fail(key, "has no value");
  return n;
}

YAML::Node YamlIn::Scalar(const char* key) {
  const YAML::Node n = Take(key);
  if (n && !n.IsScalar()) Fail(key, "expected a single value, got " + Show(n));
  return n;
}

void YamlIn::operator()(const char* key, double& v) {
  const YAML::Node n = Scalar(key);
  if (!n) return;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected a number, got " + Show(n));
  }
  if (!std::isfinite(v)) Fail(key, "expected a finite number, got " + Show(n));
}

void YamlIn::operator()(const char* key, int& v) {
  const YAML::Node n = Scalar(key);
  if (!n) return;
  try {
    v = n.as<int>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected an integer, got " + Show(n));
  }
}

void YamlIn::operator()(const char* key, std::uint64_t& v) {
  const YAML::Node n = Scalar(key);
  if (!n) return;
  if (!n.Scalar().empty() && n.Scalar()[0] == '-')
    Fail(key, "expected a non-negative integer, got " + Show(n));
  try {
    v = n.as<std::uint64_t>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected a non-negative integer, got " + Show(n));
  }
}

void YamlIn::operator()(const char* key, bool& v) {
  const YAML::Node n = Scalar(key);
  if (!n) return;
  try {
    v = n.as<bool>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected true or false, got " + Show(n));
  }
}

void YamlIn::operator()(const char* key, std::string& v) {
  const YAML::Node n = Scalar(key);
  if (n) v = n.Scalar();
}

void YamlIn::Choice(const char* key, std::string& v, const std::vector<std::string>& choices) {
  const YAML::Node n = Scalar(key);
  if (!n) return;
  for (const auto& c : choices) {
    if (c == n.Scalar()) {
      v = c;
      return;
    }
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  Fail(key, "expected one of " + list + ", got " + Show(n));
}

std::vector<double> YamlIn::Numbers(const char* key, const YAML::Node& n, std::size_t min,
                                    std::size_t max) {
  if (!n.IsSequence() || n.size() < min || n.size() > max) {
    Fail(key, min == max ? "expected a list of " + std::to_string(min) + " numbers, got " + Show(n)
                         : "expected a list of " + std::to_string(min) + " to " +
                               std::to_string(max) + " numbers");
  }
  std::vector<double> out;
  for (const auto& item : n) {
    try {
      out.push_back(item.as<double>());
    } catch (const YAML::Exception&) {
      Fail(key, "expected numbers in the list, got " + Show(item));
    }
    if (!std::isfinite(out.back())) Fail(key, "expected finite numbers");
  }
  return out;
}

void YamlIn::operator()(const char* key, Eigen::Vector2d& v) {
  const YAML::Node n = Take(key);
  if (!n) return;
  const auto x = Numbers(key, n, 2, 2);
  v = {x[0], x[1]};
}

void YamlIn::operator()(const char* key, Eigen::Vector3d& v) {
  const YAML::Node n = Take(key);
  if (!n) return;
  const auto x = Numbers(key, n, 3, 3);
  v = {x[0], x[1], x[2]};
}

void YamlIn::operator()(const char* key, std::array<double, 2>& v) {
  const YAML::Node n = Take(key);
  if (!n) return;
  const auto x = Numbers(key, n, 2, 2);
  v = {x[0], x[1]};
}

void YamlIn::operator()(const char* key, std::array<double, 4>& v) {
  const YAML::Node n = Take(key);
  if (!n) return;
  const auto x = Numbers(key, n, 4, 4);
  v = {x[0], x[1], x[2], x[3]};
}

void YamlIn::operator()(const char* key, std::array<double, 5>& v) {
  const YAML::Node n = Take(key);
  if (!n) return;
  const auto x = Numbers(key, n, 5, 5);
  v = {x[0], x[1], x[2], x[3], x[4]};
}

void YamlIn::operator()(const char* key, std::vector<Eigen::Vector3d>& v) {
  const YAML::Node n = Take(key);
  if (!n) return;
  if (!n.IsSequence()) Fail(key, "expected a list of [x, y, z] points, got " + Show(n));
  v.clear();
  for (std::size_t i = 0; i < n.size(); ++i) {
    const auto x = Numbers(key, n[i], 3, 3);
    v.push_back({x[0], x[1], x[2]});
  }
}

void YamlIn::operator()(const char* key, std::vector<double>& v) {
  const YAML::Node n = Take(key);
  if (!n) return;
  v = Numbers(key, n, 0, 1000);
}

void YamlIn::operator()(const char* key, std::vector<std::pair<double, double>>& v) {
  const YAML::Node n = Take(key);
  if (!n) return;
  if (!n.IsSequence()) Fail(key, "expected a list of [a, b] pairs, got " + Show(n));
  v.clear();
  for (std::size_t i = 0; i < n.size(); ++i) {
    const auto x = Numbers(key, n[i], 2, 2);
    v.push_back({x[0], x[1]});
  }
}

void YamlOut::Emit(const std::vector<std::pair<double, double>>& v) {
  *e_ << YAML::BeginSeq;
  for (const auto& [a, b] : v) Emit(std::array<double, 2>{a, b});
  *e_ << YAML::EndSeq;
}

void YamlIn::operator()(const char* key, std::vector<std::string>& v) {
  const YAML::Node n = Take(key);
  if (!n) return;
  if (!n.IsSequence()) Fail(key, "expected a list of names, got " + Show(n));
  v.clear();
  for (const auto& item : n) {
    if (!item.IsScalar()) Fail(key, "expected names in the list, got " + Show(item));
    v.push_back(item.Scalar());
  }
}

void YamlOut::Emit(const std::vector<std::string>& v) {
  *e_ << YAML::Flow << YAML::BeginSeq;
  for (const auto& x : v) *e_ << YAML::DoubleQuoted << x;
  *e_ << YAML::EndSeq;
}

void YamlOut::Emit(const std::vector<double>& v) {
  *e_ << YAML::Flow << YAML::BeginSeq;
  for (double x : v) Emit(x);
  *e_ << YAML::EndSeq;
}

void YamlOut::Emit(double v) {
  // Shortest text that reads back to the same double.
  char buf[32];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof(buf), "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  *e_ << std::string(buf);
}
void YamlOut::Emit(const Eigen::Vector2d& v) { Emit(std::array<double, 2>{v.x(), v.y()}); }
void YamlOut::Emit(const Eigen::Vector3d& v) {
  *e_ << YAML::Flow << YAML::BeginSeq;
  for (int i = 0; i < 3; ++i) Emit(v[i]);
  *e_ << YAML::EndSeq;
}
void YamlOut::Emit(const std::array<double, 2>& v) {
  *e_ << YAML::Flow << YAML::BeginSeq;
  for (double x : v) Emit(x);
  *e_ << YAML::EndSeq;
}
void YamlOut::Emit(const std::array<double, 4>& v) {
  *e_ << YAML::Flow << YAML::BeginSeq;
  for (double x : v) Emit(x);
  *e_ << YAML::EndSeq;
}
void YamlOut::Emit(const std::array<double, 5>& v) {
  *e_ << YAML::Flow << YAML::BeginSeq;
  for (double x : v) Emit(x);
  *e_ << YAML::EndSeq;
}
void YamlOut::Emit(const std::vector<Eigen::Vector3d>& v) {
  *e_ << YAML::BeginSeq;
  for (const auto& p : v) Emit(p);
  *e_ << YAML::EndSeq;
}

}  // namespace sylva::eval
