#include "eval/drive/export.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "eval/drive/run.hpp"
#include "sim/sensors/camera.hpp"
#include "sim/sensors/nmea.hpp"
#include "tests/file_helpers.hpp"

namespace sylva::eval {
namespace {

namespace fs = std::filesystem;

using sylva::testing::Lines;
using sylva::testing::Slurp;

Scenario Small() {
  return DefaultScenario({"scene.size_m=[60, 60]", "flight.plan=waypoints",
                          "flight.waypoints.points=[[-15, 0, 30], [15, 0, 30]]",
                          "flight.hover_s=0.5", "duration_s=3"});
}

TEST(Export, WritesEverySensorStreamInItsFormat) {
  const fs::path dir = fs::temp_directory_path() / "sylva_export_test";
  fs::remove_all(dir);
  const ExportSummary s = ExportDataset(Small(), dir.string(), nullptr);
  EXPECT_EQ(s.scans, 30);  // 3 s at 10 Hz
  int bins = 0;
  long points = 0;
  for (const auto& e : fs::directory_iterator(dir / "velodyne")) {
    ++bins;
    ASSERT_EQ(fs::file_size(e.path()) % 16, 0u);  // x y z intensity float32
    points += static_cast<long>(fs::file_size(e.path()) / 16);
    const std::string stem = e.path().stem().string();
    // Labels: 9 bytes per point, same points.
    EXPECT_EQ(fs::file_size(dir / "lidar_labels" / (stem + ".bin")),
              fs::file_size(e.path()) / 16 * 9);
  }
  EXPECT_EQ(bins, s.scans);
  EXPECT_EQ(points, s.points);
  EXPECT_EQ(Lines(dir / "times.txt").size(), static_cast<std::size_t>(s.scans));

  // PCD: the header LIO-SAM expects, then WIDTH points of 22 bytes.
  const std::string pcd = Slurp(dir / "velodyne_pcd" / "000005.pcd");
  ASSERT_NE(pcd.find("FIELDS x y z intensity ring time\n"), std::string::npos);
  const auto data = pcd.find("DATA binary\n") + 12;
  const auto width = std::stol(pcd.substr(pcd.find("WIDTH ") + 6));
  EXPECT_EQ(pcd.size() - data, static_cast<std::size_t>(width) * 22);
  EXPECT_EQ(static_cast<long>(fs::file_size(dir / "velodyne" / "000005.bin") / 16), width);

  // IMU at 400 Hz, GNSS at 5 Hz with valid NMEA, PPS at 1 Hz, ground truth at 100 Hz.
  EXPECT_EQ(Lines(dir / "imu.csv").size(), 1u + 3 * 400 + 1);
  for (const auto& line : Lines(dir / "gnss.nmea"))
    EXPECT_TRUE(sim::NmeaValid(line + "\n")) << line;
  EXPECT_EQ(Lines(dir / "gnss.nmea").size(), 5u * (3 * 5 + 1));  // GGA RMC GSA GST ZDA per epoch
  EXPECT_EQ(Lines(dir / "pps.csv").size(), 1u + 4);
  EXPECT_EQ(Lines(dir / "gt.tum").size(), 3u * 100 + 1);
  EXPECT_NE(Slurp(dir / "calib.txt").find("Tr: "), std::string::npos);
  // PPS as latched by the computers: true + offset (+ drift, jitter) of each clock.
  const auto pps = Lines(dir / "pps.csv");
  long long t = 0, nuc = 0, jetson = 0;
  ASSERT_EQ(std::sscanf(pps[2].c_str(), "%lld,%lld,%lld", &t, &nuc, &jetson), 3);
  EXPECT_NEAR((nuc - t) * 1e-9, 0.004, 1e-4);      // 4 ms ahead, 20 us jitter
  EXPECT_NEAR((jetson - t) * 1e-9, -0.011, 3e-4);  // 11 ms behind, 50 us jitter
  EXPECT_NE(Slurp(dir / "calib.yaml").find("T_body_lidar"), std::string::npos);
  // The sync board's RMC per edge, stamped on arrival by both computers.
  const auto sync = Lines(dir / "sync_nmea.csv");
  ASSERT_EQ(sync.size(), 1u + 4);
  long long edge = 0, arrived = 0, nuc_rx = 0, jetson_rx = 0;
  char sentence[200] = {0};
  ASSERT_EQ(std::sscanf(sync[2].c_str(), "%lld,%lld,%lld,%lld,\"%199[^\"]\"", &edge, &arrived,
                        &nuc_rx, &jetson_rx, sentence),
            5);
  EXPECT_EQ(edge, t);  // the same edge as pps.csv's
  EXPECT_NEAR((arrived - edge) * 1e-9, 0.1 + 10.0 * (std::strlen(sentence) + 2) / 9600, 1e-6);
  EXPECT_NEAR((nuc_rx - arrived) * 1e-9, 0.004, 1e-4);
  EXPECT_TRUE(sim::NmeaValid(std::string(sentence) + "\r\n")) << sentence;
  fs::remove_all(dir);
}

TEST(Export, StampsEachStreamInItsDeviceClock) {
  const fs::path dir = fs::temp_directory_path() / "sylva_export_clock";
  Scenario s = Small();
  s.sensors.lidar_clock = {0.5, 0, 0, {}};
  s.sensors.imu_clock = {-0.25, 100, 0, {}};
  ExportDataset(s, dir.string(), nullptr);
  const auto times = Lines(dir / "times.txt");
  // Scan 3 starts at the first firing sequence (55.296 us each) at or after 0.3 s of true time.
  EXPECT_NEAR(std::stod(times[3]), std::ceil(0.3 / 55.296e-6) * 55.296e-6 + 0.5, 1e-8);
  const auto imu = Lines(dir / "imu.csv");
  // Sample 400 is at true 1.0 s: -0.25 s + 100 ppm x 1 s.
  EXPECT_EQ(std::stoll(imu[401].substr(0, imu[401].find(','))),
            1'000'000'000LL - 250'000'000LL + 100'000LL);
  fs::remove_all(dir);
}

TEST(Export, AppliesTheScenariosPerturbations) {
  const fs::path dir = fs::temp_directory_path() / "sylva_export_perturb";
  const Scenario s = ParseScenario(R"(
scene: {size_m: [60, 60]}
flight: {plan: waypoints, hover_s: 0.5, waypoints: {points: [[-15, 0, 30], [15, 0, 30]]}}
duration_s: 3
perturb:
  - {type: dropout, sensors: [lidar], start_s: 1.0, end_s: 1.5}
  - {type: gnss_denial, start_s: 2.0, end_s: 2.6}
  - {type: dynamic_agents, count: 3, start_s: 0.5, end_s: 2.5}
)",
                                   "perturbed.yaml");
  const ExportSummary r = ExportDataset(s, dir.string(), nullptr);
  // instances.csv lists the walkers after the forest's objects.
  const std::vector<std::string> instances = Lines(dir / "instances.csv");
  ASSERT_GE(instances.size(), 4u);
  EXPECT_EQ(instances.back(), std::to_string(sim::kAgentIdBase + 2) + ",other,5,agent,-1");
  EXPECT_EQ(r.scans, 30 - 5);  // 0.5 s of a 10 Hz LiDAR missing
  EXPECT_EQ(r.perturbations.lidar_scans_dropped, 5);
  const auto fixes = Lines(dir / "gnss.csv");
  int denied = 0;
  for (std::size_t i = 1; i < fixes.size(); ++i) {
    long long t = 0;
    double lat, lon, alt;
    int quality = -1;
    ASSERT_EQ(std::sscanf(fixes[i].c_str(), "%lld,%lf,%lf,%lf,%d", &t, &lat, &lon, &alt, &quality),
              5);
    const bool in =
        t >= 2'000'000'000LL && t < 2'600'000'000LL;  // the receiver clock has no offset by default
    EXPECT_EQ(quality == 0, in) << fixes[i];
    denied += quality == 0;
  }
  EXPECT_EQ(denied, 3);  // 2.0, 2.2, 2.4 s
  fs::remove_all(dir);
}

TEST(Export, RendersStereoAndMultispectralImagesWhenAskedTo) {
  const fs::path dir = fs::temp_directory_path() / "sylva_export_cameras";
  Scenario s = Small();
  s.duration_s = 0.3;
  s.sensors.cameras.enabled = true;
  const ExportSummary r = ExportDataset(s, dir.string(), nullptr);
  // 0.3 s: stereo at 0, 0.1, 0.2, 0.3 s (2 images each), multispectral at 15 Hz: 5 frames.
  EXPECT_EQ(r.camera_frames, 4 * 2 + 5);
  for (const char* f : {"image_2/000003.png", "image_3/000003.png", "nir/000004.png"}) {
    const std::string png = Slurp(dir / f);
    ASSERT_GT(png.size(), 8u) << f;
    EXPECT_EQ(png.substr(1, 3), "PNG") << f;
  }
  EXPECT_EQ(fs::file_size(dir / "image_2_depth" / "000000.bin"), 640u * 480 * 4);
  // instances.csv names every instance: the terrain and each of the forest's objects.
  const std::vector<std::string> rows = Lines(dir / "instances.csv");
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0], "id,class,class_id,kind,tree");
  EXPECT_EQ(rows.size(), MakeForest(s).objects.size() + 2);
  EXPECT_EQ(rows[1], "0,ground,0,terrain,-1");
  std::map<std::uint32_t, int> class_of;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    std::stringstream line(rows[r]);
    std::string id, name, cls;
    std::getline(line, id, ',');
    std::getline(line, name, ',');
    std::getline(line, cls, ',');
    class_of[static_cast<std::uint32_t>(std::stoul(id))] = std::stoi(cls);
  }
  // Per-pixel classes: the class of each pixel's instance, 255 for the sky.
  const std::string instances = Slurp(dir / "image_2_instances" / "000000.bin"),
                    classes = Slurp(dir / "image_2_classes" / "000000.bin");
  ASSERT_EQ(instances.size(), 640u * 480 * 4);
  ASSERT_EQ(classes.size(), 640u * 480);
  std::set<int> seen;
  for (std::size_t i = 0; i < classes.size(); ++i) {
    std::uint32_t id;
    std::memcpy(&id, &instances[4 * i], 4);
    const int cls = static_cast<unsigned char>(classes[i]);
    seen.insert(cls);
    if (id == sim::kSkyId) {
      ASSERT_EQ(cls, 255) << i;
    } else {
      ASSERT_EQ(class_of.count(id), 1u) << id;
      ASSERT_EQ(cls, class_of[id]) << i;
    }
  }
  EXPECT_TRUE(seen.count(0)) << "no ground in view";
  EXPECT_TRUE(seen.count(1) || seen.count(2) || seen.count(3) || seen.count(4))
      << "no tree, fuel or rock in view";
  EXPECT_EQ(Lines(dir / "times_cam.txt").size(), 4u);
  EXPECT_EQ(Lines(dir / "times_nir.txt").size(), 5u);
  EXPECT_NE(Slurp(dir / "calib.txt").find("P3: "), std::string::npos);
  const std::string calib = Slurp(dir / "calib.yaml");
  for (const char* key : {"cameras:", "  left:", "  right:", "  multispectral:", "T_body_camera:",
                          "intrinsics:", "distortion: [0, 0, 0, 0, 0]"}) {
    EXPECT_NE(calib.find(key), std::string::npos) << key;
  }
  fs::remove_all(dir);
}

TEST(Export, IsBitIdenticalWhateverTheThreadCount) {
  const fs::path a = fs::temp_directory_path() / "sylva_export_a",
                 b = fs::temp_directory_path() / "sylva_export_b";
  ExportDataset(Small(), a.string(), nullptr, 1);
  ExportDataset(Small(), b.string(), nullptr, 3);
  for (const char* f :
       {"velodyne/000012.bin", "velodyne_pcd/000029.pcd", "imu.csv", "gnss.nmea", "gt.tum"}) {
    EXPECT_EQ(Slurp(a / f), Slurp(b / f)) << f;
  }
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Export, CameraImagesAreBitIdenticalWhateverTheRendererCount) {
  const fs::path a = fs::temp_directory_path() / "sylva_export_cam_a",
                 b = fs::temp_directory_path() / "sylva_export_cam_b";
  Scenario s = Small();
  s.duration_s = 0.2;
  s.sensors.cameras.enabled = true;
  ExportDataset(s, a.string(), nullptr, 1);
  ExportDataset(s, b.string(), nullptr, 2);  // two EGL contexts rendering at once
  for (const char* f : {"image_2/000001.png", "image_3/000002.png", "image_2_depth/000002.bin",
                        "image_2_instances/000000.bin", "image_2_classes/000001.bin",
                        "nir/000003.png", "times_cam.txt", "times_nir.txt"}) {
    const std::string one = Slurp(a / f);
    EXPECT_FALSE(one.empty()) << f;
    EXPECT_EQ(one, Slurp(b / f)) << f;
  }
  fs::remove_all(a);
  fs::remove_all(b);
}

}  // namespace
}  // namespace sylva::eval
