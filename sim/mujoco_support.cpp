#include "sim/mujoco_support.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <cstring>
#include <mutex>

namespace sylva::sim {
namespace {

std::atomic<long> g_warnings{0};
std::mutex g_warning_mutex;
std::string g_last_warning;

void OnError(const char* msg) { throw MujocoError(std::string("MuJoCo error: ") + msg); }

void OnWarning(const char* msg) {
  ++g_warnings;
  {
    std::lock_guard<std::mutex> lock(g_warning_mutex);
    g_last_warning = msg;
  }
  spdlog::warn("MuJoCo: {}", msg);
}

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = OnError;
    mju_user_warning = OnWarning;
  });
}

long MujocoWarningCount() { return g_warnings.load(); }

std::string LastMujocoWarning() {
  std::lock_guard<std::mutex> lock(g_warning_mutex);
  return g_last_warning;
}

MjModelPtr LoadMjcfString(const std::string& xml, const std::string& what,
                          const std::vector<std::pair<std::string, std::string>>& files) {
  InstallMujocoHandlers();
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "model.xml";
  std::vector<std::pair<std::string, std::string>> all = files;
  all.emplace_back(name, xml);
  for (const auto& [file, bytes] : all) {
    if (mj_makeEmptyFileVFS(vfs.get(), file.c_str(), static_cast<int>(bytes.size())) != 0) {
      mj_deleteVFS(vfs.get());
      throw MujocoError(what + ": MuJoCo VFS cannot take " + file);
    }
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), file.c_str())], bytes.data(), bytes.size());
  }
  char error[1024] = {0};
  mjModel* model = mj_loadXML(name, vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (!model) throw MujocoError(what + ": MuJoCo could not compile the model: " + error);
  return MjModelPtr(model);
}

}  // namespace sylva::sim
