#include "eval/config/yaml_document.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "eval/config/config_error.hpp"

namespace sylva::eval {

std::string KeyPath(const std::string& where, const std::string& key) {
  return where.empty() ? key : where + "." + key;
}

YamlDocument YamlDocument::Load(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot read the " + what);
  std::stringstream ss;
  ss << in.rdbuf();
  return Parse(ss.str(), path);
}

YamlDocument YamlDocument::Parse(const std::string& text, const std::string& source_name) {
  try {
    return YamlDocument(YAML::Load(text), source_name);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name + ":" + std::to_string(e.mark.line + 1) +
                      ": not valid YAML: " + e.msg);
  }
}

void YamlDocument::Fail(const YAML::Node& at, const std::string& key,
                        const std::string& message) const {
  const int line = at.Mark().line >= 0 ? at.Mark().line + 1 : 0;
  throw ConfigError(file_ + (line > 0 ? ":" + std::to_string(line) : "") + ": " + key + ": " +
                    message);
}

void YamlDocument::ExpectMap(const std::string& kind, const std::string& keys_hint) const {
  if (!root_.IsMap())
    throw ConfigError(file_ + ": " + kind + " is a map of keys (" + keys_hint + ")");
}

void YamlDocument::CheckDuplicateKeys(const YAML::Node& n, const std::string& where) const {
  if (n.IsMap()) {
    std::set<std::string> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string k = it->first.Scalar(), path = KeyPath(where, k);
      if (!seen.insert(k).second) Fail(it->first, path, "duplicate key");
      CheckDuplicateKeys(it->second, path);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      CheckDuplicateKeys(n[i], where + "[" + std::to_string(i) + "]");
  }
}

void YamlDocument::CheckKeys(const YAML::Node& map, const std::string& where,
                             const std::set<std::string>& known) const {
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (known.count(k)) continue;
    std::string list;
    for (const auto& x : known) list += (list.empty() ? "" : ", ") + x;
    Fail(it->first, KeyPath(where, k), "unknown key (known here: " + list + ")");
  }
}

std::string YamlDocument::Text(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) Fail(n, key, "expected a single value (number, true/false or text)");
  return n.Scalar();
}

std::vector<std::string> YamlDocument::TextList(const YAML::Node& n, const std::string& key) const {
  if (!n.IsSequence() || n.size() == 0) Fail(n, key, "expected a non-empty list of values");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n.size(); ++i)
    out.push_back(Text(n[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

double YamlDocument::Number(const YAML::Node& n, const std::string& key) const {
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    Fail(n, key, "expected a number");
  }
  if (!std::isfinite(v)) Fail(n, key, "expected a finite number");
  return v;
}

}  // namespace sylva::eval
