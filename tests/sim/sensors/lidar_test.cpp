#include "sim/sensors/lidar.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "sim/sensors/vlp32c.hpp"
#include "tests/sim/test_forests.hpp"

namespace sylva::sim {
namespace {

using testing::Straight;

// A vertical wall facing -x at x = `x`, as a thin disc (its flat cap is exact in the mesh).
std::uint32_t AddWall(scenes::Forest* f, double x, double radius, std::uint16_t material) {
  return testing::AddObject(
      f, scenes::SemanticClass::kOther, "wall",
      scenes::SegmentPart(scenes::Shape::kCylinder, {x, 0, 10}, {x + 1, 0, 10}, radius, material));
}

LidarConfig Noiseless() {
  LidarConfig c;
  c.range_sigma_m = 0;
  c.dropout_strength_scale = 1e-9;  // every return detected
  return c;
}

TEST(Lidar, FiresEveryLaserOnScheduleFromInsideAClosedRoom) {
  scenes::Forest f = testing::FlatForest(200);
  testing::AddEllipsoid(&f, {0, 0, 10}, {60, 60, 60});  // a room that every beam hits
  const World w(f, testing::NoRender());
  const LidarSimulator lidar(w, Noiseless(), 1);
  const LidarFrame frame = lidar.Scan(Straight({0, 0, 10}, Eigen::Vector3d::Zero(), 1.0), 0);
  const int sequences =
      static_cast<int>(std::ceil(0.1 / (kFiringSequenceUs * 1e-6)));  // 1809 at 10 Hz
  ASSERT_EQ(frame.scan.points.size(), static_cast<std::size_t>(sequences * 32));
  for (std::size_t i = 0; i < frame.scan.points.size(); ++i) {
    const auto& p = frame.scan.points[i];
    const int seq = static_cast<int>(i / 32), laser = static_cast<int>(i % 32);
    ASSERT_EQ(p.ring, laser);
    ASSERT_NEAR(p.time_offset_s, FiringTimeUs(seq, laser) * 1e-6, 1e-7);  // float seconds
    // The elevation of each point is its laser's.
    const double elevation = std::atan2(p.z, std::hypot(p.x, p.y)) * 180 / M_PI;
    ASSERT_NEAR(elevation, Vlp32cBeams()[laser].elevation_deg, 1e-3);
  }
  EXPECT_EQ(frame.stats.rays, sequences * 32);
  EXPECT_EQ(frame.stats.out_of_range, 0);
}

TEST(Lidar, TheHeadTurnsClockwiseAtTheRotationRate) {
  scenes::Forest f = testing::FlatForest(200);
  testing::AddEllipsoid(&f, {0, 0, 10}, {60, 60, 60});
  const World w(f, testing::NoRender());
  const LidarSimulator lidar(w, Noiseless(), 1);
  const LidarFrame frame = lidar.Scan(Straight({0, 0, 10}, Eigen::Vector3d::Zero(), 1.0), 0);
  // Laser 5 (elevation 0, offset -1.4 deg) a quarter turn into the scan points at azimuth 90 - 1.4
  // deg clockwise from forward, i.e. to the right (-y).
  const std::size_t seq = static_cast<std::size_t>(std::lround(0.025 / (kFiringSequenceUs * 1e-6)));
  const auto& p = frame.scan.points[seq * 32 + 5];
  const double azimuth = std::atan2(-p.y, p.x) * 180 / M_PI;
  EXPECT_NEAR(azimuth, 360.0 * 10 * p.time_offset_s - 1.4, 1e-3);
  EXPECT_NEAR(azimuth, 90 - 1.4, 0.2);
}

TEST(Lidar, MotionDistortsAScanByVelocityTimesTime) {
  scenes::Forest f = testing::FlatForest(200);
  const std::uint32_t wall = AddWall(&f, 30, 40, 0);
  const World w(f, testing::NoRender());
  const double v = 5.0;  // towards the wall
  const LidarSimulator lidar(w, Noiseless(), 1);
  const LidarFrame frame = lidar.Scan(Straight({0, 0, 10}, {v, 0, 0}, 2.0), 3);
  const double stamp = msgs::NsToSeconds(frame.true_stamp_ns);
  double x_min = 1e9, x_max = -1e9;
  int n = 0;
  for (std::size_t i = 0; i < frame.scan.points.size(); ++i) {
    if (frame.truth[i].object_id != wall) continue;
    const auto& p = frame.scan.points[i];
    // In the sensor frame at firing time the wall is at 30 - v t.
    EXPECT_NEAR(p.x, 30.0 - v * (stamp + p.time_offset_s), 2e-3) << i;  // float points
    x_min = std::min<double>(x_min, p.x), x_max = std::max<double>(x_max, p.x);
    ++n;
  }
  EXPECT_GT(n, 1000);
  // The wall is seen around azimuth 0, at the start and the end of the scan: 0.5 m apart.
  EXPECT_NEAR(x_max - x_min, v / 10.0, 0.02);
}

TEST(Lidar, IntensityFollowsReflectivityIncidenceAndRange) {
  scenes::Forest f = testing::FlatForest(300);
  const std::uint16_t bark = f.MaterialIndex("bark_birch");
  const std::uint32_t near = AddWall(&f, 15, 60, bark);
  const std::uint32_t far = testing::AddObject(
      &f, scenes::SemanticClass::kOther, "wall",
      scenes::SegmentPart(scenes::Shape::kCylinder, {-90, 0, 10}, {-91, 0, 10}, 60, bark));
  const World w(f, testing::NoRender());
  const LidarConfig c = Noiseless();
  const LidarSimulator lidar(w, c, 1);
  const LidarFrame frame = lidar.Scan(Straight({0, 0, 10}, Eigen::Vector3d::Zero(), 1.0), 0);
  const double rho = f.materials[bark].lidar_903;
  std::map<std::uint32_t, std::pair<double, int>> mean;  // per wall: sum of intensity, count
  for (std::size_t i = 0; i < frame.scan.points.size(); ++i) {
    const auto& p = frame.scan.points[i];
    const std::uint32_t id = frame.truth[i].object_id;
    if (id != near && id != far) continue;
    // The walls face the sensor along x: cos(incidence) = |x| / range.
    const double r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    const double expected =
        255 * rho * std::abs(p.x) / r / (1 + std::pow(r / c.intensity_half_range_m, 2));
    EXPECT_NEAR(p.intensity, expected, 1.0) << "range " << r;  // quantised to integers
    if (std::abs(p.x) / r > 0.98)
      mean[id].first += p.intensity, ++mean[id].second;  // near-normal only
  }
  ASSERT_GT(mean[near].second, 20);
  ASSERT_GT(mean[far].second, 20);
  // At normal incidence only range differs: 1 / (1 + (r / 100 m)^2) is 0.98 at 15 m, 0.55 at 90 m.
  EXPECT_GT(mean[near].first / mean[near].second, 1.5 * mean[far].first / mean[far].second);
}

TEST(Lidar, RangeNoiseHasTheConfiguredSigma) {
  scenes::Forest f = testing::FlatForest(200);
  const std::uint32_t wall = AddWall(&f, 20, 60, 0);
  const World w(f, testing::NoRender());
  for (double sigma : {0.015, 0.05}) {
    LidarConfig c;
    c.dropout_strength_scale = 1e-9;
    c.range_sigma_m = sigma;
    const LidarFrame frame =
        LidarSimulator(w, c, 9).Scan(Straight({0, 0, 10}, Eigen::Vector3d::Zero(), 1.0), 0);
    double sum = 0, sum2 = 0, expected2 = 0;
    int n = 0;
    for (std::size_t i = 0; i < frame.scan.points.size(); ++i) {
      if (frame.truth[i].object_id != wall) continue;
      const auto& p = frame.scan.points[i];
      const double err = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z) - frame.truth[i].true_range_m;
      sum += err, sum2 += err * err, ++n;
      expected2 += sigma * sigma;
    }
    ASSERT_GT(n, 5000);
    // The sample sd of n >= 5000 normal draws is within 4 / sqrt(2n) < 4 % of sigma.
    EXPECT_NEAR(std::sqrt(sum2 / n), std::sqrt(expected2 / n), 0.04 * std::sqrt(expected2 / n))
        << sigma;
    EXPECT_NEAR(sum / n, 0.0, 4 * std::sqrt(expected2 / n) / std::sqrt(n));
  }
}

TEST(Lidar, RangeNoiseSigmaAddsThePercentageOfRangeInQuadrature) {
  EXPECT_DOUBLE_EQ(RangeNoiseSigma(0.015, 0, 80), 0.015);  // exactly the ranging sigma
  EXPECT_DOUBLE_EQ(RangeNoiseSigma(0.03, 2, 2), 0.05);     // hypot(0.03, 0.04)
  EXPECT_DOUBLE_EQ(RangeNoiseSigma(0, 1, 50), 0.5);
}

TEST(Lidar, WeakReturnsDropOutAsTheModelSays) {
  scenes::Forest f = testing::FlatForest(400);
  const std::uint16_t ash = f.MaterialIndex("ash");
  const std::uint32_t wall = AddWall(&f, 150, 150, ash);  // dark and far
  const World w(f, testing::NoRender());
  LidarConfig c;
  c.range_sigma_m = 0;
  const LidarFrame frame =
      LidarSimulator(w, c, 4).Scan(Straight({0, 0, 10}, Eigen::Vector3d::Zero(), 1.0), 0);
  // Expected detections: sum over firings that reach the wall of 1 - exp(-s / scale).
  double expected = 0;
  int seen = 0;
  for (std::size_t i = 0; i < frame.scan.points.size(); ++i)
    seen += frame.truth[i].object_id == wall;
  // Every firing towards the wall: within the disc's angular extent (|y|, |z - 10| small at x =
  // 150).
  const double rho = f.materials[ash].lidar_903;
  const double period = 0.1;
  for (long k = 0; k * kFiringSequenceUs * 1e-6 < period; ++k) {
    for (int laser = 0; laser < 32; ++laser) {
      const double t = FiringTimeUs(static_cast<int>(k), laser) * 1e-6;
      const Eigen::Vector3d d =
          LidarSimulator::BeamDirection(Vlp32cBeams()[laser].elevation_deg,
                                        360 * 10 * t + Vlp32cBeams()[laser].azimuth_offset_deg);
      if (d.x() <= 0) continue;
      const double r = 150 / d.x();
      const Eigen::Vector3d hit = r * d;
      if (std::hypot(hit.y(), hit.z()) > 150 || hit.z() + 10 < 0 || r > c.max_range_m)
        continue;  // misses the disc
      const double s = rho * d.x() * std::pow(100 / r, 2);
      expected += 1 - std::exp(-s / c.dropout_strength_scale);
    }
  }
  EXPECT_GT(frame.stats.dropped, 100);
  EXPECT_NEAR(seen, expected, 4 * std::sqrt(expected) + 20);  // binomial spread + edge firings
}

TEST(Lidar, DualReturnsSeeThroughTheEdgesOfFoliage) {
  scenes::Forest f = testing::FlatForest(200);
  const std::uint32_t wall = AddWall(&f, 25, 60, 0);
  const std::uint32_t clump = testing::AddEllipsoid(&f, {10, 0, 10}, {0.3, 1.5, 1.5});
  const World w(f, testing::NoRender());
  LidarConfig c = Noiseless();
  c.dual_return = true;
  c.divergence_mrad = 20;
  const LidarFrame dual =
      LidarSimulator(w, c, 2).Scan(Straight({0, 0, 10}, Eigen::Vector3d::Zero(), 1.0), 0);
  // Firings (same ring and time) with a strongest return on the clump and a last one on the wall.
  std::map<std::pair<int, float>, std::vector<std::size_t>> by_firing;
  for (std::size_t i = 0; i < dual.scan.points.size(); ++i) {
    by_firing[{dual.scan.points[i].ring, dual.scan.points[i].time_offset_s}].push_back(i);
  }
  int through = 0;
  for (const auto& [key, idx] : by_firing) {
    ASSERT_LE(idx.size(), 2u);
    if (idx.size() == 2 && dual.truth[idx[0]].return_kind == 1 &&
        dual.truth[idx[1]].return_kind == 2) {
      const auto& a = dual.truth[idx[0]];
      const auto& b = dual.truth[idx[1]];
      if ((a.object_id == clump && b.object_id == wall) ||
          (a.object_id == wall && b.object_id == clump))
        ++through;
    }
  }
  EXPECT_GT(through, 5);
  c.dual_return = false;
  const LidarFrame single =
      LidarSimulator(w, c, 2).Scan(Straight({0, 0, 10}, Eigen::Vector3d::Zero(), 1.0), 0);
  EXPECT_LT(single.scan.points.size(), dual.scan.points.size());
  for (const auto& t : single.truth) EXPECT_EQ(t.return_kind, 0);
}

TEST(Lidar, RangeLimitsAreRespected) {
  scenes::Forest f = testing::FlatForest(600);
  AddWall(&f, 250, 250, 0);  // beyond the 200 m maximum
  const World w(f, testing::NoRender());
  LidarConfig c = Noiseless();
  c.min_range_m = 12;  // the ground within 12 m is dropped (sensor 10 m up)
  const LidarFrame frame =
      LidarSimulator(w, c, 1).Scan(Straight({0, 0, 10}, Eigen::Vector3d::Zero(), 1.0), 0);
  for (const auto& t : frame.truth) {
    EXPECT_GE(t.true_range_m, 12 - 1e-3);
    EXPECT_LE(t.true_range_m, 200 + 1e-3);
    EXPECT_EQ(t.object_id, 0u);  // only the ground: the wall is out of range
  }
  EXPECT_GT(frame.stats.out_of_range, 0);
}

TEST(Lidar, ScansAreReproducibleInAnyOrder) {
  const World w(testing::FlatForest(100), testing::NoRender());
  const LidarSimulator lidar(w, LidarConfig{}, 7);
  const Trajectory t = Straight({0, 0, 5}, {1, 0, 0}, 1.0);
  const LidarFrame b1 = lidar.Scan(t, 4), a = lidar.Scan(t, 2), b2 = lidar.Scan(t, 4);
  ASSERT_EQ(b1.scan.points.size(), b2.scan.points.size());
  for (std::size_t i = 0; i < b1.scan.points.size(); ++i) {
    ASSERT_EQ(b1.scan.points[i].x, b2.scan.points[i].x);
    ASSERT_EQ(b1.scan.points[i].intensity, b2.scan.points[i].intensity);
  }
  EXPECT_NE(a.true_stamp_ns, b1.true_stamp_ns);
  EXPECT_EQ(lidar.ScanCount(t), 10);
  EXPECT_THROW(LidarSimulator(
                   w,
                   [] {
                     LidarConfig c;
                     c.rotation_hz = 30;
                     return c;
                   }(),
                   1),
               std::invalid_argument);
}

}  // namespace
}  // namespace sylva::sim
