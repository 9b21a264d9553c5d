#include "eval/drive/dataset.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "eval/config/config_error.hpp"

namespace sylva::eval {
namespace fs = std::filesystem;

msgs::LidarScan ReadPcd(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Header: lines up to and including DATA.
  std::vector<std::string> fields;
  std::vector<int> sizes;
  std::vector<char> types;
  long points = -1;
  std::size_t offset = 0;
  std::string data;
  for (int line_no = 1; offset < bytes.size(); ++line_no) {
    const std::size_t end = bytes.find('\n', offset);
    if (end == std::string::npos)
      throw ConfigError(path + ":" + std::to_string(line_no) + ": header ends without DATA");
    std::istringstream line(bytes.substr(offset, end - offset));
    offset = end + 1;
    std::string key;
    line >> key;
    const std::string where = path + ":" + std::to_string(line_no);
    if (key.empty() || key[0] == '#') continue;
    if (key == "FIELDS") {
      for (std::string f; line >> f;) fields.push_back(f);
    } else if (key == "SIZE") {
      for (int v; line >> v;) sizes.push_back(v);
    } else if (key == "TYPE") {
      for (char v; line >> v;) types.push_back(v);
    } else if (key == "POINTS") {
      if (!(line >> points) || points < 0) throw ConfigError(where + ": POINTS must be a count");
    } else if (key == "DATA") {
      line >> data;
      if (data != "binary")
        throw ConfigError(where + ": only DATA binary is read (got '" + data + "')");
      break;
    }
  }
  if (data.empty()) throw ConfigError(path + ": no DATA line");
  if (fields.size() != sizes.size() || fields.size() != types.size())
    throw ConfigError(path + ": FIELDS, SIZE and TYPE disagree in length");
  std::map<std::string, std::pair<std::size_t, int>> at;  // field -> (byte offset in a point, size)
  std::size_t stride = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    at[fields[i]] = {stride, sizes[i]};
    stride += static_cast<std::size_t>(sizes[i]);
  }
  for (const char* f : {"x", "y", "z"}) {
    if (!at.count(f) || at[f].second != 4)
      throw ConfigError(path + ": field " + f + " (float32) is missing");
  }
  if (bytes.size() - offset != stride * static_cast<std::size_t>(points)) {
    throw ConfigError(path + ": byte " + std::to_string(offset) + ": " +
                      std::to_string(bytes.size() - offset) + " data bytes for " +
                      std::to_string(points) + " points of " + std::to_string(stride) + " bytes");
  }
  const auto get = [&](const char* name, std::size_t base, auto* out) {
    const auto it = at.find(name);
    if (it == at.end() || it->second.second != static_cast<int>(sizeof(*out))) return;
    std::memcpy(out, bytes.data() + base + it->second.first, sizeof(*out));
  };
  msgs::LidarScan scan;
  scan.points.resize(static_cast<std::size_t>(points));
  for (long i = 0; i < points; ++i) {
    const std::size_t base = offset + static_cast<std::size_t>(i) * stride;
    msgs::LidarPoint& p = scan.points[static_cast<std::size_t>(i)];
    get("x", base, &p.x), get("y", base, &p.y), get("z", base, &p.z);
    get("intensity", base, &p.intensity), get("ring", base, &p.ring),
        get("time", base, &p.time_offset_s);
  }
  return scan;
}

namespace {

std::vector<std::string> Lines(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string() + ": cannot open");
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

}  // namespace

namespace {

double ScanPeriod(const std::vector<msgs::TimeNs>& stamps) {
  std::vector<msgs::TimeNs> gaps;
  for (std::size_t k = 1; k < stamps.size(); ++k) gaps.push_back(stamps[k] - stamps[k - 1]);
  if (gaps.empty()) return 0;
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  const double period = msgs::NsToSeconds(gaps[gaps.size() / 2]);
  return period >= 0.04 && period <= 0.25 ? period : 0;
}

}  // namespace

Dataset OpenDataset(const std::string& dir) {
  Dataset d;
  d.dir = dir;
  const fs::path root(dir);
  if (!fs::is_directory(root)) throw ConfigError("--dataset " + dir + ": not a folder");
  const fs::path pcd = root / "velodyne_pcd";
  if (!fs::is_directory(pcd))
    throw ConfigError(pcd.string() + ": missing (the LiDAR scans as PCD with ring and time)");
  for (const auto& e : fs::directory_iterator(pcd)) {
    if (e.path().extension() == ".pcd") d.scan_files.push_back(e.path().string());
  }
  std::sort(d.scan_files.begin(), d.scan_files.end());
  const std::vector<std::string> times = Lines(root / "times.txt");
  for (std::size_t i = 0; i < times.size(); ++i) {
    char* end = nullptr;
    const double t = std::strtod(times[i].c_str(), &end);
    if (end == times[i].c_str() || !std::isfinite(t))
      throw ConfigError((root / "times.txt").string() + ":" + std::to_string(i + 1) +
                        ": expected a time in seconds");
    d.scan_stamps_ns.push_back(static_cast<msgs::TimeNs>(std::llround(t * 1e9)));
  }
  if (d.scan_stamps_ns.size() != d.scan_files.size()) {
    throw ConfigError((root / "times.txt").string() + ": " +
                      std::to_string(d.scan_stamps_ns.size()) + " stamps for " +
                      std::to_string(d.scan_files.size()) + " scans in velodyne_pcd/");
  }
  d.scan_period_s = ScanPeriod(d.scan_stamps_ns);
  const std::vector<std::string> imu = Lines(root / "imu.csv");
  for (std::size_t i = 1; i < imu.size(); ++i) {  // a header line first
    msgs::ImuSample s;
    long long t = 0;
    double v[6];
    if (std::sscanf(imu[i].c_str(), "%lld,%lf,%lf,%lf,%lf,%lf,%lf", &t, &v[0], &v[1], &v[2], &v[3],
                    &v[4], &v[5]) != 7)
      throw ConfigError((root / "imu.csv").string() + ":" + std::to_string(i + 1) +
                        ": expected t_ns,ax,ay,az,gx,gy,gz");
    s.stamp_ns = t;
    s.accel_mps2 = Eigen::Vector3d(v[0], v[1], v[2]);
    s.gyro_radps = Eigen::Vector3d(v[3], v[4], v[5]);
    d.imu.push_back(s);
  }
  if (fs::exists(root / "gnss.csv")) {
    const std::vector<std::string> gnss = Lines(root / "gnss.csv");
    for (std::size_t i = 1; i < gnss.size(); ++i) {  // a header line first
      msgs::GnssFix f;
      long long t = 0;
      double e = 0, n = 0, u = 0;
      if (std::sscanf(gnss[i].c_str(), "%lld,%lf,%lf,%lf,%d,%d,%lf,%lf,%lf,%lf", &t,
                      &f.latitude_deg, &f.longitude_deg, &f.altitude_m, &f.quality, &f.satellites,
                      &f.hdop, &e, &n, &u) != 10)
        throw ConfigError(
            (root / "gnss.csv").string() + ":" + std::to_string(i + 1) +
            ": expected "
            "t_ns,lat_deg,lon_deg,alt_m,quality,satellites,hdop,sigma_e_m,sigma_n_m,sigma_u_m");
      f.stamp_ns = t;
      f.sigma_enu_m = Eigen::Vector3d(e, n, u);
      d.gnss.push_back(f);
    }
  }
  const fs::path calib = root / "calib.yaml";
  try {
    const YAML::Node c = YAML::LoadFile(calib.string());
    const YAML::Node T = c["T_body_lidar"];
    if (!T || !T.IsSequence() || T.size() != 16)
      throw ConfigError(calib.string() + ": T_body_lidar must be 16 numbers (a 4 x 4 matrix)");
    Eigen::Matrix4d M;
    for (int k = 0; k < 16; ++k) M(k / 4, k % 4) = T[k].as<double>();
    d.T_body_lidar.matrix() = M;
  } catch (const YAML::Exception& e) {
    throw ConfigError(calib.string() + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (fs::exists(root / "gt.tum")) d.ground_truth = ReadTum((root / "gt.tum").string());
  return d;
}

}  // namespace sylva::eval
