#include "eval/metrics/tum.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "eval/config/config_error.hpp"

namespace sylva::eval {

void WriteTum(const std::vector<TumPose>& poses, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  char line[256];
  for (const auto& p : poses) {
    const Eigen::Quaterniond q = p.q.normalized();
    std::snprintf(line, sizeof(line), "%.6f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", p.t_s, p.p.x(),
                  p.p.y(), p.p.z(), q.x(), q.y(), q.z(), q.w());
    out << line;
  }
  if (!out) throw std::runtime_error("failed writing " + path);
}

std::vector<TumPose> ReadTum(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open trajectory file");
  std::vector<TumPose> poses;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    TumPose p;
    double qx, qy, qz, qw;
    if (!(ss >> p.t_s >> p.p.x() >> p.p.y() >> p.p.z() >> qx >> qy >> qz >> qw))
      throw ConfigError(path + ":" + std::to_string(n) + ": expected 't x y z qx qy qz qw'");
    const std::string where = path + ":" + std::to_string(n);
    if (!std::isfinite(p.t_s) || !p.p.allFinite() || !std::isfinite(qx + qy + qz + qw))
      throw ConfigError(where + ": a value is not a finite number");
    if (!poses.empty() && !(p.t_s > poses.back().t_s))
      throw ConfigError(where + ": timestamps must increase (" + std::to_string(p.t_s) + " after " +
                        std::to_string(poses.back().t_s) + ")");
    p.q = Eigen::Quaterniond(qw, qx, qy, qz);
    if (std::abs(p.q.norm() - 1.0) > 1e-3)
      throw ConfigError(path + ":" + std::to_string(n) + ": quaternion is not unit length");
    poses.push_back(p);
  }
  return poses;
}

}  // namespace sylva::eval
