#pragma once
// The `sylva` subcommands. Each returns the process exit code: 0 success, 2 bad input.

#include <string>
#include <vector>

namespace sylva::eval::cli {

struct RunArgs {
  std::string scenario;                 // empty: the built-in default
  std::string out;                      // empty: runs/<scenario name>
  std::vector<std::string> overrides;   // --set key.path=value
  bool quiet = false;
};
int Run(const RunArgs& args);

struct SceneArgs {
  std::string stand = "mixed_broadleaf";
  std::string size = "100x100";         // WxH in metres
  std::uint64_t seed = 1;
  std::string out;
  std::vector<std::string> overrides;   // --set scene.params.KEY=value
};
int Scene(const SceneArgs& args);

}  // namespace sylva::eval::cli
