#pragma once
// The scene file (scene.json): a forest written out completely, so that loading it gives the
// identical forest (and writing that again gives the identical bytes).

#include <stdexcept>
#include <string>

#include "scenes/forest.hpp"

namespace sylva::scenes {

// Bad scene file: the message names the file and the JSON location (or byte offset).
class SceneFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string SceneToJson(const Forest& forest);
Forest SceneFromJson(const std::string& text, const std::string& source_name);

void SaveScene(const Forest& forest, const std::string& path);  // throws std::runtime_error on I/O
Forest LoadScene(const std::string& path);                      // throws SceneFileError

}  // namespace sylva::scenes
