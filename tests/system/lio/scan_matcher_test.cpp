#include "system/lio/scan_matcher.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "random/rng.hpp"
#include "scenes/generator.hpp"
#include "sim/sensors/lidar.hpp"
#include "system/lio/features.hpp"
#include "system/lio/so3.hpp"
#include "tests/sim/test_forests.hpp"

namespace sylva::lio {
namespace {

// Features of one simulated VLP-32C scan from a hovering sensor (no motion: no deskew needed).
ScanFeatures FeaturesAt(const sim::World& w, const Eigen::Vector3d& p) {
  sim::LidarConfig c;  // nominal noise (3 cm), dropout, intensity
  const sim::LidarSimulator lidar(w, c, 7);
  return ExtractFeatures(lidar.Scan(sim::testing::Hover(p, 0.3), 0).scan);
}

Eigen::Isometry3d At(const Eigen::Vector3d& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = p;
  return T;
}

class ScanMatcherTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    world_ =
        new sim::World(scenes::GenerateForest(scenes::StandPreset("mixed_broadleaf"), 50, 50, 2),
                       sim::testing::NoRender());
  }
  static void TearDownTestSuite() { delete world_; }
  static sim::World* world_;
};
sim::World* ScanMatcherTest::world_ = nullptr;

TEST_F(ScanMatcherTest, ConvergesOnAForestScanFromHalfAMetreAndFiveDegreesOff) {
  const sim::World& w = *world_;
  const double z = w.GroundHeight(0, 0) + 2.5;  // under the canopy, among the trunks
  // The map: features of scans from two other places 1.5 m away, at their true poses.
  PointMap edge_map(1.0), plane_map(1.0);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(1.5, 0, z), Eigen::Vector3d(0, -1.5, z)}) {
    const ScanFeatures f = FeaturesAt(w, p);
    edge_map.Add(f.edges, At(p));
    plane_map.Add(f.planes, At(p));
  }
  ASSERT_GT(edge_map.size(), 200u);
  ASSERT_GT(plane_map.size(), 500u);
  const ScanFeatures scan = FeaturesAt(w, {0, 0, z});
  const Eigen::Isometry3d truth = At({0, 0, z});
  Eigen::Isometry3d guess = truth;
  guess.linear() =
      Exp(Eigen::Vector3d(0.03, -0.02, 1.0).normalized() * (5 * M_PI / 180)) * guess.linear();
  guess.translation() += Eigen::Vector3d(0.3, -0.3, 0.2).normalized() * 0.5;
  const MatchResult r = MatchScanToMap(scan.edges, scan.planes, edge_map, plane_map, guess);
  EXPECT_TRUE(r.converged) << r.iterations << " iterations";
  EXPECT_FALSE(r.degenerate) << r.min_eigenvalue;
  EXPECT_LT((r.T_map_sensor.translation() - truth.translation()).norm(), 0.05);
  EXPECT_LT(Log(r.T_map_sensor.linear().transpose() * truth.linear()).norm() * 180 / M_PI, 0.3);
  EXPECT_GT(r.plane_matches, 200);
  EXPECT_LT(r.rms_m, 0.2);  // all matched residuals, outliers included (3 cm range noise)
}

// Seen from above, tree crowns curve away on every side. Fitted to five map neighbours, their
// planes and lines lie inside the crown by about the neighbourhood's sag; measured from there, a
// scan registered from its own true pose sank by 1-4 cm (and the odometry by about 1 cm per
// keyframe over the canopy). Measured from the nearest neighbour, it must not.
double MeanHeightErrorOverTheCanopy(const sim::World& w, ResidualAnchor anchor) {
  sim::LidarConfig lc;
  lc.range_sigma_m = 0;  // geometry alone: the bias is not noise
  lc.T_body_lidar.linear() = Eigen::AngleAxisd(30 * M_PI / 180, Eigen::Vector3d::UnitY())
                                 .toRotationMatrix();  // pitched down
  const sim::LidarSimulator lidar(w, lc, 7);
  const Eigen::Vector3d p(0, 0, w.GroundHeight(0, 0) + 28);
  const sim::Trajectory hover = sim::testing::Hover(p, 1.0);
  const Eigen::Isometry3d T = At(p) * lc.T_body_lidar;  // the sensor's true pose
  FeatureConfig fc;
  fc.all_plane_points = true;
  const auto features = [&](int scan) {
    ScanFeatures f = ExtractFeatures(lidar.Scan(hover, scan).scan, fc);
    f.edges = VoxelDownsample(f.edges, 0.2);
    f.planes = VoxelDownsample(f.planes, 0.4);
    return f;
  };
  // The map as the odometry builds it: a keyframe's filtered features, placed and filtered again.
  const ScanFeatures key = features(0);
  PointMap edge_map(1.0), plane_map(1.0);
  const Eigen::Isometry3f Tf = T.cast<float>();
  std::vector<Eigen::Vector3f> edges, planes;
  for (const auto& q : key.edges) edges.push_back(Tf * q);
  for (const auto& q : key.planes) planes.push_back(Tf * q);
  for (const auto& q : VoxelDownsample(edges, 0.2)) edge_map.Add(q);
  for (const auto& q : VoxelDownsample(planes, 0.4)) plane_map.Add(q);
  MatcherConfig mc;
  mc.residual_anchor = anchor;
  double sum = 0;
  const int n = 6;
  for (int k = 1; k <= n; ++k) {
    const ScanFeatures f = features(k);
    const MatchResult r = MatchScanToMap(f.edges, f.planes, edge_map, plane_map, T, mc);
    EXPECT_GT(r.plane_matches, 300) << r.edge_matches;
    sum += r.T_map_sensor.translation().z() - T.translation().z();
  }
  return sum / n;
}

TEST_F(ScanMatcherTest, ACanopySeenFromAboveRegistersAtItsOwnHeight) {
  const double nearest = MeanHeightErrorOverTheCanopy(*world_, ResidualAnchor::kNearest);
  const double centroid = MeanHeightErrorOverTheCanopy(*world_, ResidualAnchor::kCentroid);
  EXPECT_LT(std::abs(nearest), 0.005) << nearest;  // -0.2 cm
  EXPECT_LT(centroid, -0.01) << centroid;          // -1.6 cm: the bias the nearest anchor removes
}

TEST(PointMap, NearestAgreesWithABruteForceSearch) {
  // Random points in a 6 m cube with 1 m cells; queries anywhere in it, k of 1, 5 and 16, radii
  // that reach one or two cells.
  random::Rng rng(3, "scan_matcher_test.nearest");
  std::vector<Eigen::Vector3f> points;
  PointMap map(1.0);
  for (int i = 0; i < 2000; ++i) {
    points.emplace_back(rng.Uniform(-3, 3), rng.Uniform(-3, 3), rng.Uniform(-3, 3));
    map.Add(points.back());
  }
  for (int t = 0; t < 300; ++t) {
    const Eigen::Vector3f q(rng.Uniform(-3.5, 3.5), rng.Uniform(-3.5, 3.5), rng.Uniform(-3.5, 3.5));
    for (const int k : {1, 5, 16}) {
      for (const double radius : {0.3, 1.0, 1.7}) {
        std::vector<std::pair<float, Eigen::Vector3f>> all;
        for (const auto& p : points) {
          if ((p - q).norm() <= radius) all.emplace_back((p - q).squaredNorm(), p);
        }
        std::sort(all.begin(), all.end(),
                  [](const auto& a, const auto& b) { return a.first < b.first; });
        const std::vector<Eigen::Vector3f> got = map.Nearest(q, k, radius);
        ASSERT_EQ(got.size(), std::min<std::size_t>(k, all.size()))
            << "k " << k << " radius " << radius;
        for (std::size_t i = 0; i < got.size(); ++i)
          ASSERT_FLOAT_EQ((got[i] - q).squaredNorm(), all[i].first) << i;
      }
    }
  }
}

TEST(ScanMatcher, AFlatClearingIsDegenerateAndTheUpdateStaysOutOfItsFreeDirections) {
  // Only the ground: nothing fixes x, y or yaw. The matcher must say so and leave them alone.
  PointMap edges(1.0), plane_map(1.0);
  std::vector<Eigen::Vector3f> planes;
  for (int i = -20; i <= 20; ++i) {
    for (int j = -20; j <= 20; ++j) {
      plane_map.Add(Eigen::Vector3f(0.5f * i, 0.5f * j, 0.0f));
      if (std::abs(i) < 15 && std::abs(j) < 15 && (i + j) % 3 == 0)
        planes.push_back(Eigen::Vector3f(0.5f * i + 0.1f, 0.5f * j, -2.0f));
    }
  }
  Eigen::Isometry3d guess =
      At({0.3, -0.2, 2.3});  // the sensor 2 m above the ground; 0.3 m too high
  const MatchResult r = MatchScanToMap({}, planes, edges, plane_map, guess);
  EXPECT_TRUE(r.degenerate);
  EXPECT_LT(r.min_eigenvalue, 100);
  EXPECT_NEAR(r.T_map_sensor.translation().z(), 2.0, 0.01);  // height is constrained: fixed
  EXPECT_NEAR(r.T_map_sensor.translation().x(), 0.3, 1e-6);  // free: untouched, not wandering
  EXPECT_NEAR(r.T_map_sensor.translation().y(), -0.2, 1e-6);
  EXPECT_TRUE(r.T_map_sensor.matrix().allFinite());
}

TEST(ScanMatcher, NothingToMatchKeepsTheInitialPose) {
  const PointMap empty;
  const Eigen::Isometry3d guess = At({1, 2, 3});
  const MatchResult r =
      MatchScanToMap({Eigen::Vector3f(1, 0, 0)}, {Eigen::Vector3f(0, 1, 0)}, empty, empty, guess);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.T_map_sensor.isApprox(guess));
  EXPECT_EQ(r.edge_matches + r.plane_matches, 0);
}

TEST(PointMap, FindsTheNearestPointsWithinTheRadius) {
  PointMap m(0.5);
  for (int i = 0; i < 10; ++i) m.Add(Eigen::Vector3f(0.3f * i, 0, 0));
  const auto nn = m.Nearest(Eigen::Vector3f(0.95f, 0.1f, 0), 3, 1.0);
  ASSERT_EQ(nn.size(), 3u);
  EXPECT_FLOAT_EQ(nn[0].x(), 0.9f);
  EXPECT_FLOAT_EQ(nn[1].x(), 1.2f);
  EXPECT_FLOAT_EQ(nn[2].x(), 0.6f);
  EXPECT_TRUE(m.Nearest(Eigen::Vector3f(10, 10, 10), 3, 1.0).empty());
}

}  // namespace
}  // namespace sylva::lio
