#pragma once
// The document layer of the one YAML reader: loading a file or text, and strict reads of its
// nodes, every error a ConfigError naming the file, the line and the key:
//   "sweeps/noise.yaml:12: axes[0].values: expected a non-empty list of values".
// Scenarios bind their nodes to structs on top of this (yaml_config.hpp); sweep and gate files,
// whose maps hold keys of the user's choosing, read their nodes with it directly.

#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

namespace sylva::eval {

class YamlDocument {
 public:
  // `what` names the file's kind in messages ("scenario file", "sweep file").
  static YamlDocument Load(const std::string& path, const std::string& what);
  // Text read as the document `source_name` (used in messages).
  static YamlDocument Parse(const std::string& text, const std::string& source_name);

  const YAML::Node& root() const { return root_; }
  const std::string& file() const { return file_; }

  // "file:line: key: message" at the node's line (the file alone when the node has none).
  [[noreturn]] void Fail(const YAML::Node& at, const std::string& key,
                         const std::string& message) const;
  // The root must be a map; `keys_hint` says which ("name, base, axes, ...").
  void ExpectMap(const std::string& kind, const std::string& keys_hint) const;
  // The first key repeated in any map under `node` ("file:line: path: duplicate key").
  void CheckDuplicateKeys(const YAML::Node& node, const std::string& where) const;
  // Every key of `map` is one of `known` ("unknown key (known here: a, b)").
  void CheckKeys(const YAML::Node& map, const std::string& where,
                 const std::set<std::string>& known) const;

  // A single value as its text.
  std::string Text(const YAML::Node& n, const std::string& key) const;
  // A non-empty list of single values, as text.
  std::vector<std::string> TextList(const YAML::Node& n, const std::string& key) const;
  // A finite number.
  double Number(const YAML::Node& n, const std::string& key) const;

 private:
  YamlDocument(YAML::Node root, std::string file)
      : root_(std::move(root)), file_(std::move(file)) {}
  YAML::Node root_;
  std::string file_;
};

// `where` joined with `key` by a dot ("axes[0]" + "key"), or `key` alone at the top.
std::string KeyPath(const std::string& where, const std::string& key);

}  // namespace sylva::eval
