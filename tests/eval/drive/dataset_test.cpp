#include "eval/drive/dataset.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "eval/config/config_error.hpp"
#include "eval/drive/export.hpp"
#include "eval/scenario/scenario.hpp"

namespace sylva::eval {
namespace {
namespace fs = std::filesystem;

// A 2 s hop exported once per test process (CTest runs each test in a process of its own, two
// at a time: the folder is the process's).
const fs::path& Exported() {
  static const fs::path dir =
      fs::temp_directory_path() / ("sylva_dataset_test_" + std::to_string(getpid()));
  if (!fs::exists(dir / "times.txt")) {
    fs::remove_all(dir);
    ExportDataset(DefaultScenario({"scene.size_m=[60, 60]", "flight.plan=waypoints",
                                   "flight.waypoints.points=[[-15, 0, 30], [15, 0, 30]]",
                                   "flight.hover_s=0.5", "duration_s=2"}),
                  dir.string(), nullptr);
  }
  return dir;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Dataset, ReadsWhatTheExportWrote) {
  const Dataset d = OpenDataset(Exported().string());
  ASSERT_EQ(d.scan_files.size(), 20u);
  EXPECT_EQ(d.scan_stamps_ns.size(), 20u);
  EXPECT_NEAR(d.scan_period_s, 0.1,
              1e-4);              // 10 Hz, read off the stamps (the LiDAR clock's jitter aside)
  EXPECT_EQ(d.imu.size(), 801u);  // 400 Hz for 2 s, both ends
  EXPECT_NEAR(d.T_body_lidar.translation().z(), 0.1, 1e-12);
  ASSERT_TRUE(d.ground_truth.has_value());
  const msgs::LidarScan s = ReadPcd(d.scan_files[3]);
  // The KITTI .bin of the same scan holds the same points (16 bytes each).
  const auto bin = Exported() / "velodyne" / "000003.bin";
  ASSERT_EQ(s.points.size() * 16, fs::file_size(bin));
  std::ifstream in(bin, std::ios::binary);
  float xyzi[4];
  in.read(reinterpret_cast<char*>(xyzi), sizeof(xyzi));
  EXPECT_EQ(s.points[0].x, xyzi[0]);
  EXPECT_EQ(s.points[0].z, xyzi[2]);
  bool rings = false;
  double max_time = 0;
  for (const auto& p : s.points)
    rings |= p.ring > 0, max_time = std::max<double>(max_time, p.time_offset_s);
  EXPECT_TRUE(rings);
  EXPECT_NEAR(max_time, 0.1, 0.002);  // one revolution
  fs::remove_all(Exported());
}

TEST(Dataset, BadFilesAreNamedWithTheLineOrByte) {
  const fs::path bad =
      fs::temp_directory_path() / ("sylva_dataset_bad_" + std::to_string(getpid()));
  fs::remove_all(bad);
  fs::copy(Exported(), bad, fs::copy_options::recursive);
  // A truncated PCD: the error gives the byte where its data starts.
  const std::string pcd = (bad / "velodyne_pcd" / "000000.pcd").string();
  fs::resize_file(pcd, fs::file_size(pcd) - 7);
  EXPECT_NE(ErrorOf([&] { ReadPcd(pcd); }).find("000000.pcd: byte "), std::string::npos);
  std::ofstream(pcd) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nPOINTS "
                        "1\nDATA ascii\n1 2 3\n";
  EXPECT_NE(ErrorOf([&] { ReadPcd(pcd); }).find("000000.pcd:7: only DATA binary"),
            std::string::npos);
  // Stamps and scans that do not pair up; an IMU line that is not numbers; a bad extrinsic.
  std::ofstream(bad / "times.txt", std::ios::app) << "99.0\n";
  EXPECT_NE(ErrorOf([&] { OpenDataset(bad.string()); }).find("times.txt: 21 stamps for 20 scans"),
            std::string::npos);
  fs::copy_file(Exported() / "times.txt", bad / "times.txt", fs::copy_options::overwrite_existing);
  std::ofstream(bad / "imu.csv", std::ios::app) << "12,a,b\n";
  EXPECT_NE(ErrorOf([&] { OpenDataset(bad.string()); }).find("imu.csv:803: expected t_ns"),
            std::string::npos);
  fs::copy_file(Exported() / "imu.csv", bad / "imu.csv", fs::copy_options::overwrite_existing);
  std::ofstream(bad / "calib.yaml") << "T_body_lidar: [1, 0, 0]\n";
  EXPECT_NE(ErrorOf([&] {
              OpenDataset(bad.string());
            }).find("calib.yaml: T_body_lidar must be 16 numbers"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { OpenDataset((bad / "nothing").string()); }).find("not a folder"),
            std::string::npos);
  fs::remove_all(bad);
  fs::remove_all(Exported());
}

}  // namespace
}  // namespace sylva::eval
