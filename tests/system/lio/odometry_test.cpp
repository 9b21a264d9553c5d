#include "system/lio/odometry.hpp"

#include <gtest/gtest.h>

#include "random/rng.hpp"
#include "sim/sensors/imu.hpp"
#include "sim/sensors/lidar.hpp"
#include "system/lio/so3.hpp"
#include "tests/sim/test_forests.hpp"

namespace sylva::lio {
namespace {

// A stand of trunks with crowns and shrubs on flat ground, with a 4 m wide lane along x.
scenes::Forest Stand() {
  scenes::Forest f = sim::testing::FlatForest(120);
  random::Rng rng(5, "odometry_test.stand");
  for (int i = 0; i < 400; ++i) {
    const double x = rng.Uniform(-55, 55), y = rng.Uniform(-55, 55);
    if (std::abs(y) < 2.5) continue;
    const double r = rng.Uniform(0.1, 0.3), h = rng.Uniform(8, 16);
    sim::testing::AddTrunk(&f, x, y, r, h);
    sim::testing::AddEllipsoid(&f, {x, y, h}, {2, 2, 1.5});
    if (i % 3 == 0) sim::testing::AddEllipsoid(&f, {x + 1.5, y, 0.4}, {0.6, 0.6, 0.4});
  }
  return f;
}

// A second of hover (the IMU's gravity alignment), then from rest along the lane to 3 m/s in
// 2 s, yawing gently, 2 m above the ground.
sim::Trajectory Flight(double seconds) {
  sim::Trajectory t;
  for (int i = 0; i <= static_cast<int>((seconds + 1) * 1000); ++i) {
    const double s = std::max(0.0, i * 1e-3 - 1.0);
    sim::BodyState b;
    b.t_ns = i * 1'000'000LL;
    const bool hover = i * 1e-3 < 1.0;
    const double x = s < 2 ? 0.75 * s * s : 3 + 3 * (s - 2), vx = s < 2 ? 1.5 * s : 3,
                 ax = !hover && s < 2 ? 1.5 : 0;
    b.p_world_body = Eigen::Vector3d(-40 + x, 0, 2);
    b.v_world = Eigen::Vector3d(vx, 0, 0);
    b.a_world = Eigen::Vector3d(ax, 0, 0);
    const double yaw = 0.15 * std::sin(0.8 * s), rate = hover ? 0.0 : 0.12 * std::cos(0.8 * s);
    b.q_world_body = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    b.omega_body = Eigen::Vector3d(0, 0, rate);
    b.alpha_body = Eigen::Vector3d(0, 0, hover ? 0.0 : -0.096 * std::sin(0.8 * s));
    t.push_back(b);
  }
  return t;
}

TEST(Odometry, TracksASimulatedFlightThroughTheTrunks) {
  const sim::World world(Stand(), sim::testing::NoRender());
  const double seconds = 12;
  const sim::Trajectory truth = Flight(seconds);
  sim::LidarConfig lc;  // nominal: 3 cm noise, dropout, motion distortion
  const sim::LidarSimulator lidar(world, lc, 3);
  const sim::ImuRecord imu = sim::SimulateImu(truth, sim::ImuConfig{}, 3);

  LidarInertialOdometry lio(lc.T_body_lidar);
  std::size_t next_imu = 0;
  const int scans = lidar.ScanCount(truth);
  Eigen::Isometry3d first_truth = Eigen::Isometry3d::Identity();
  double worst = 0, last_error = 0;
  int keyframes = 0, registered = 0;
  for (int k = 10; k < scans; ++k) {  // LiDAR from 1 s on: the hover's IMU aligns gravity
    const sim::LidarFrame frame = lidar.Scan(truth, k);
    const msgs::TimeNs scan_end = frame.scan.stamp_ns + 100'000'000;
    while (next_imu < imu.samples.size() && imu.samples[next_imu].stamp_ns <= scan_end)
      lio.AddImu(imu.samples[next_imu++]);
    const ScanEstimate e = lio.AddScan(frame.scan);
    ASSERT_TRUE(e.T_world_body.matrix().allFinite()) << "scan " << k;
    const sim::BodyState b = sim::Interpolate(truth, frame.true_stamp_ns);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = b.q_world_body.toRotationMatrix();
    T.translation() = b.p_world_body;
    if (k == 10) first_truth = T;
    // The odometry's world is the first body pose, gravity-aligned (here: the truth's, level).
    const Eigen::Isometry3d expected = first_truth.inverse() * T;
    last_error = (e.T_world_body.translation() - expected.translation()).norm();
    worst = std::max(worst, last_error);
    keyframes += e.keyframe;
    registered += e.registered;
  }
  // 33 m in 12 s: a drift under 1 % and no jump anywhere.
  EXPECT_LT(last_error, 0.33);
  EXPECT_LT(worst, 0.4);
  EXPECT_GE(registered, scans - 11);
  EXPECT_GE(keyframes, 25);  // one per metre or so
  EXPECT_LE(keyframes, 40);
  EXPECT_EQ(lio.imu_rejected(), 0);
}

TEST(Odometry, ARecordingThatStartsWithTheScanIsStillGravityAligned) {
  // A body at rest, pitched 30 deg: the IMU starts with the first scan, so only the samples
  // during that scan can give gravity's direction.
  const Eigen::Matrix3d R = Exp(Eigen::Vector3d(0, 30 * M_PI / 180, 0));
  LidarInertialOdometry lio(Eigen::Isometry3d::Identity());
  for (int i = 0; i <= 40; ++i) {
    msgs::ImuSample s;
    s.stamp_ns = 1'000'000 + i * 2'500'000LL;  // from 1 ms after the scan starts
    s.accel_mps2 = R.transpose() * Eigen::Vector3d(0, 0, kGravity);
    lio.AddImu(s);
  }
  msgs::LidarScan scan;
  scan.stamp_ns = 0;
  const ScanEstimate e = lio.AddScan(scan);
  // The estimated attitude maps the measured specific force back to straight up.
  const Eigen::Vector3d up = e.T_world_body.linear() * (R.transpose() * Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(up.z(), 1.0, 1e-9);
}

TEST(Odometry, ALidarDropoutFallsBackOnTheImuWithoutNan) {
  const sim::World world(Stand(), sim::testing::NoRender());
  const sim::Trajectory truth = Flight(4);
  sim::LidarConfig lc;
  const sim::LidarSimulator lidar(world, lc, 3);
  const sim::ImuRecord imu = sim::SimulateImu(truth, sim::ImuConfig{}, 3);
  LidarInertialOdometry lio(lc.T_body_lidar);
  std::size_t next_imu = 0;
  for (int k = 10; k < lidar.ScanCount(truth); ++k) {
    sim::LidarFrame frame = lidar.Scan(truth, k);
    if (k >= 20 && k < 35) frame.scan.points.clear();  // 1.5 s without LiDAR returns
    const msgs::TimeNs scan_end = frame.scan.stamp_ns + 100'000'000;
    while (next_imu < imu.samples.size() && imu.samples[next_imu].stamp_ns <= scan_end)
      lio.AddImu(imu.samples[next_imu++]);
    msgs::ImuSample bad;
    bad.stamp_ns = scan_end + 1;
    bad.accel_mps2.x() = NAN;
    lio.AddImu(bad);  // refused, counted
    const ScanEstimate e = lio.AddScan(frame.scan);
    EXPECT_TRUE(e.T_world_body.matrix().allFinite() && e.v_world.allFinite()) << k;
    if (k >= 20 && k < 35) {
      EXPECT_FALSE(e.registered) << k;
    }
  }
  EXPECT_GT(lio.imu_rejected(), 0);
}

}  // namespace
}  // namespace sylva::lio
