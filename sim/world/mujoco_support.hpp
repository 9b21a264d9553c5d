#pragma once
// MuJoCo 2.2.2 plumbing: our own error/warning handlers (the library's default error handler
// waits for Enter and exits) and loading a model from an in-memory MJCF string.

#include <mujoco/mujoco.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace sylva::sim {

class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Installs Sylva's handlers (idempotent, thread-safe): errors throw MujocoError, warnings are
// counted and logged. Every function here calls it; call it before using MuJoCo directly.
void InstallMujocoHandlers();

// Number of MuJoCo warnings seen by our handler since the process started.
long MujocoWarningCount();
std::string LastMujocoWarning();

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// Compiles MJCF text (written, with `files`, to a temporary folder that is removed afterwards);
// throws MujocoError with the compiler's message (`what` names the model in the message).
// `files` are extra (name, bytes) files the MJCF refers to by name, e.g. a heightfield or meshes.
MjModelPtr LoadMjcfString(const std::string& xml, const std::string& what,
                          const std::vector<std::pair<std::string, std::string>>& files = {});

}  // namespace sylva::sim
