#include "sim/world/mujoco_support.hpp"

#include <spdlog/spdlog.h>
#include <stdlib.h>  // mkdtemp

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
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
  // MuJoCo's virtual file system holds at most 2000 files, and a forest's render model has more
  // meshes: the model and its files go to a private temporary folder instead, removed once MuJoCo
  // has compiled them (the model holds its own copy of everything).
  std::string pattern = (std::filesystem::temp_directory_path() / "sylva_mjcf_XXXXXX").string();
  if (!mkdtemp(pattern.data()))
    throw MujocoError(what + ": cannot make a temporary folder: " + std::strerror(errno));
  const std::filesystem::path dir(pattern);
  struct Remove {
    std::filesystem::path dir;
    ~Remove() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  } remove{dir};
  const auto write = [&](const std::string& name, const std::string& bytes) {
    std::ofstream out(dir / name, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw MujocoError(what + ": cannot write " + (dir / name).string());
  };
  for (const auto& [file, bytes] : files) write(file, bytes);
  write("model.xml", xml);
  char error[1024] = {0};
  mjModel* model = mj_loadXML((dir / "model.xml").c_str(), nullptr, error, sizeof(error));
  if (!model) throw MujocoError(what + ": MuJoCo could not compile the model: " + error);
  return MjModelPtr(model);
}

}  // namespace sylva::sim
