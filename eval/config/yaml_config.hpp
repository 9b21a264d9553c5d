#pragma once
// Strict two-way YAML binding for config structs. A config is described once by a visit function
//   template <class V> void Visit(V& v, MyConfig& c) { v("speed_mps", c.speed_mps); ... }
// and read with YamlIn (unknown keys, wrong types and bad values are ConfigErrors naming file,
// line and key) or written with YamlOut (the fully resolved config).

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <array>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "eval/config/config_error.hpp"

namespace sylva::eval {

// Where each key came from: file lines and --set overrides. Shared by all YamlIn of one document.
class ConfigSource {
 public:
  explicit ConfigSource(std::string file) : file_(std::move(file)) {}
  void RecordLine(const std::string& key_path, int line) {
    if (line > 0) lines_[key_path] = line;  // nodes made by --set have no line
  }
  // `shown_as`: the path as the user wrote it, when it differs (perturb.outliers.ratio for
  // perturb[0].ratio).
  void RecordOverride(const std::string& key_path, const std::string& text,
                      const std::string& shown_as = "") {
    overrides_[key_path] = text;
    if (!shown_as.empty()) aliases_[key_path] = shown_as;
  }
  // "file.yaml:12", "--set a.b=3", or the file alone when the key has no line.
  std::string Locate(const std::string& key_path) const;
  [[noreturn]] void Fail(const std::string& key_path, const std::string& message) const;
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::map<std::string, int> lines_;
  std::string Shown(const std::string& key_path) const;  // "--set path=value" as written
  std::map<std::string, std::string> overrides_;
  std::map<std::string, std::string> aliases_;
};

// Applies "a.b.c=value" (value parsed as YAML) to `root`, creating maps as needed. In a list of
// maps the key after the list's is an index or a `type`: "perturb.outliers.ratio=0.1" sets the
// first item of type outliers, appended when there is none; `typed_lists` names the top-level
// keys that hold such lists, so that a missing one is started as a list.
void ApplyOverride(const std::string& assignment, YAML::Node* root, ConfigSource* source,
                   const std::vector<std::string>& typed_lists = {});

class YamlIn {
 public:
  static constexpr bool kReading = true;
  YamlIn(const YAML::Node& map, std::string path, ConfigSource* source);
  // Fails on the first key of this map that no visit asked for, listing the known keys.
  void Finish() const;

  void operator()(const char* key, double& v);
  void operator()(const char* key, int& v);
  void operator()(const char* key, std::uint64_t& v);
  void operator()(const char* key, bool& v);
  void operator()(const char* key, std::string& v);
  void operator()(const char* key, Eigen::Vector2d& v);
  void operator()(const char* key, Eigen::Vector3d& v);
  void operator()(const char* key, std::array<double, 2>& v);
  void operator()(const char* key, std::array<double, 4>& v);
  void operator()(const char* key, std::array<double, 5>& v);
  void operator()(const char* key, std::vector<Eigen::Vector3d>& v);
  void operator()(const char* key, std::vector<double>& v);
  void operator()(const char* key, std::vector<std::string>& v);
  void operator()(const char* key, std::vector<std::pair<double, double>>& v);
  // A list of maps, each visited by f(YamlIn&, T&).
  template <class T, class F>
  void List(const char* key, std::vector<T>* items, F&& f) {
    const YAML::Node n = Take(key);
    if (!n) return;
    if (!n.IsSequence()) Fail(key, "expected a list");
    items->clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      T item{};
      {
        YamlIn sub(n[i], Join(key) + "[" + std::to_string(i) + "]", source_);
        f(sub, item);
        sub.Finish();
      }
      items->push_back(item);
    }
  }
  template <class F>
  void Section(const char* key, F&& f) {
    const YAML::Node n = Take(key);
    if (n && !n.IsMap() && !n.IsNull()) Fail(key, "expected a map of keys");
    YamlIn sub(n && n.IsMap() ? n : YAML::Node(YAML::NodeType::Map), Join(key), source_);
    f(sub);
    sub.Finish();
  }
  // One of `choices` (the value stays when the key is absent).
  void Choice(const char* key, std::string& v, const std::vector<std::string>& choices);
  bool Has(const char* key) const { return map_.IsMap() && map_[key]; }
  [[noreturn]] void Fail(const char* key, const std::string& message) const {
    source_->Fail(Join(key), message);
  }
  std::string Join(const char* key) const { return path_.empty() ? key : path_ + "." + key; }

 private:
  YAML::Node Take(const char* key);
  YAML::Node Scalar(const char* key);
  std::vector<double> Numbers(const char* key, const YAML::Node& n, std::size_t min,
                              std::size_t max);
  YAML::Node map_;
  std::string path_;
  ConfigSource* source_;
  std::set<std::string> taken_;
};

class YamlOut {
 public:
  static constexpr bool kReading = false;
  explicit YamlOut(YAML::Emitter* e) : e_(e) {}
  template <class T>
  void operator()(const char* key, T& v) {
    *e_ << YAML::Key << key << YAML::Value;
    Emit(v);
  }
  template <class T, class F>
  void List(const char* key, std::vector<T>* items, F&& f) {
    *e_ << YAML::Key << key << YAML::Value << YAML::BeginSeq;
    for (T& item : *items) {
      *e_ << YAML::BeginMap;
      f(*this, item);
      *e_ << YAML::EndMap;
    }
    *e_ << YAML::EndSeq;
  }
  template <class F>
  void Section(const char* key, F&& f) {
    *e_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    f(*this);
    *e_ << YAML::EndMap;
  }
  void Choice(const char* key, std::string& v, const std::vector<std::string>&) { (*this)(key, v); }

 private:
  void Emit(double v);
  void Emit(int v) { *e_ << v; }
  void Emit(std::uint64_t v) { *e_ << v; }
  void Emit(bool v) { *e_ << v; }
  void Emit(const std::string& v) { *e_ << YAML::DoubleQuoted << v; }
  void Emit(const Eigen::Vector2d& v);
  void Emit(const Eigen::Vector3d& v);
  void Emit(const std::array<double, 2>& v);
  void Emit(const std::array<double, 4>& v);
  void Emit(const std::array<double, 5>& v);
  void Emit(const std::vector<Eigen::Vector3d>& v);
  void Emit(const std::vector<double>& v);
  void Emit(const std::vector<std::string>& v);
  void Emit(const std::vector<std::pair<double, double>>& v);
  YAML::Emitter* e_;
};

}  // namespace sylva::eval
