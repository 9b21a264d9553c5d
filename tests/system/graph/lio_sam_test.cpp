#include "system/graph/lio_sam.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "random/rng.hpp"
#include "sim/sensors/imu.hpp"
#include "sim/sensors/lidar.hpp"
#include "tests/sim/test_forests.hpp"

namespace sylva::graph {
namespace {

// Trunks with crowns along a lane, or (trees = false) a bare clearing: flat ground only, which
// constrains neither horizontal translation nor yaw.
scenes::Forest Lane(bool trees) {
  scenes::Forest f = sim::testing::FlatForest(120);
  if (!trees) return f;
  random::Rng rng(5, "lio_sam_test.lane");
  for (int i = 0; i < 400; ++i) {
    const double x = rng.Uniform(-55, 55), y = rng.Uniform(-55, 55);
    if (std::abs(y) < 2.5) continue;
    const double h = rng.Uniform(8, 16);
    sim::testing::AddTrunk(&f, x, y, rng.Uniform(0.1, 0.3), h);
    sim::testing::AddEllipsoid(&f, {x, y, h}, {2, 2, 1.5});
  }
  return f;
}

struct Result {
  int scans = 0, keyframes = 0, degenerate = 0, unregistered = 0;
  bool finite = true;
  double last_error_m = 0;
};

// A second of hover, 1.5 s at 1 m/s^2, then 1.5 m/s along the lane, 2 m up.
sim::Trajectory Flight(double seconds) {
  sim::Trajectory t;
  for (int i = 0; i <= static_cast<int>(seconds * 1000); ++i) {
    const double s = i * 1e-3, u = std::clamp(s - 1.0, 0.0, 1.5);
    sim::BodyState b;
    b.t_ns = i * 1'000'000LL;
    const double x = 0.5 * u * u + 1.5 * std::max(0.0, s - 2.5);
    b.p_world_body = Eigen::Vector3d(-40 + x, 0, 2);
    b.v_world = Eigen::Vector3d(u, 0, 0);
    b.a_world = Eigen::Vector3d(s > 1.0 && s < 2.5 ? 1.0 : 0.0, 0, 0);
    t.push_back(b);
  }
  return t;
}

// Scans whose start falls in [gap_from, gap_to) s are not sent (the IMU goes on).
Result Fly(bool trees, double seconds, double gap_from, double gap_to, StackConfig cfg = {}) {
  const sim::World world(Lane(trees), sim::testing::NoRender());
  const sim::Trajectory truth = Flight(seconds);
  sim::LidarConfig lc;
  const sim::LidarSimulator lidar(world, lc, 3);
  const sim::ImuRecord imu = sim::SimulateImu(truth, sim::ImuConfig{}, 3);
  LioSam stack(lc.T_body_lidar, cfg);
  Result r;
  std::size_t next = 0;
  for (int k = 0; k < lidar.ScanCount(truth); ++k) {
    const sim::LidarFrame frame = lidar.Scan(truth, k);
    const double t = msgs::NsToSeconds(frame.true_stamp_ns);
    while (next < imu.samples.size() &&
           imu.samples[next].stamp_ns <= frame.scan.stamp_ns + 100'000'000)
      stack.AddImu(imu.samples[next++]);
    if (t >= gap_from && t < gap_to) continue;
    const StackScan s = stack.AddScan(frame.scan);
    r.finite = r.finite && s.front.T_world_body.matrix().allFinite() && s.front.v_world.allFinite();
    r.degenerate += s.front.degenerate;
    r.unregistered += !s.front.registered;
    ++r.scans;
    // The stack's world starts at the first body pose (level here, yaw zero).
    const Eigen::Vector3d moved =
        sim::Interpolate(truth, frame.true_stamp_ns).p_world_body - truth[0].p_world_body;
    r.last_error_m = (s.front.T_world_body.translation() - moved).norm();
  }
  for (const auto& [stamp, T] : stack.Keyframes()) r.finite = r.finite && T.matrix().allFinite();
  r.keyframes = static_cast<int>(stack.Keyframes().size());
  EXPECT_EQ(r.keyframes, static_cast<int>(stack.front_end().keyframes().size()));
  EXPECT_EQ(stack.back_end_stats().failed_solves, 0);
  return r;
}

TEST(LioSam, AFiveSecondLidarDropoutNeitherCrashesNorProducesNan) {
  const Result r = Fly(true, 12, 4, 9);  // no scans for 5 s in the middle
  EXPECT_TRUE(r.finite);
  EXPECT_EQ(r.scans, 70);
  EXPECT_GE(r.keyframes, 8);
  // The IMU carried the pose through the gap and the scans after it registered again.
  EXPECT_LT(r.last_error_m, 1.0);
}

TEST(LioSam, ADegenerateClearingIsDetectedAndStaysFinite) {
  StackConfig off;
  off.back_end.enabled = false;
  const Result fe = Fly(false, 6, 1e9, 1e9, off);

  const Result r = Fly(false, 6, 1e9, 1e9);
  EXPECT_TRUE(r.finite);
  EXPECT_GT(r.degenerate, r.scans / 2);  // flat ground: horizontal translation unconstrained
  EXPECT_LT(r.last_error_m, 1.0);        // the IMU holds the unconstrained directions
  EXPECT_LT(r.last_error_m, 0.5 * fe.last_error_m);  // which the front end alone cannot
}

TEST(LioSam, TheStackChecksItsOwnSettingsNamingTheKey) {
  StackConfig c;
  EXPECT_EQ(c.Validate(), "");  // the defaults
  c.front_end.keyframe_m = 0;
  EXPECT_EQ(c.Validate(), "front_end.keyframe_m: must be a positive number");
  c = StackConfig{};
  c.front_end.degenerate_eigenvalue = -1;  // the scan matcher's, under front_end
  EXPECT_EQ(c.Validate(), "front_end.degenerate_eigenvalue: must be a positive number");
  c = StackConfig{};
  c.front_end.max_planes_per_subregion = 0;  // the feature extractor's
  EXPECT_EQ(c.Validate(), "front_end.max_planes_per_subregion: must be in [1, 1000]");
  c = StackConfig{};
  c.back_end.window_keyframes = 1;
  EXPECT_EQ(c.Validate(), "back_end.window_keyframes: must be at least 2");
  c = StackConfig{};
  c.back_end.loop_closure.sigma_m = 0;  // its own section beside back_end, as the YAML has it
  EXPECT_EQ(c.Validate(), "loop_closure.sigma_m: must be a positive number");
  c = StackConfig{};
  c.back_end.gps.global_every = 0;
  EXPECT_EQ(c.Validate(), "gps.global_every: must be at least 1");
  c = StackConfig{};
  c.back_end.imu_factors.min_sigma_v = std::nan("");
  EXPECT_EQ(c.Validate(), "imu_factors.min_sigma_v: must be a positive number");
  c = StackConfig{};
  c.back_end.odometry_factors.degenerate_scale = 0.5;
  EXPECT_EQ(c.Validate(), "odometry_factors.degenerate_scale: must be at least 1");
}

}  // namespace
}  // namespace sylva::graph
