#include "system/lio/deskew.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "system/lio/so3.hpp"

namespace sylva::lio {
namespace {

// A box room (walls at x = +-10, y = +-8, floor z = -3, ceiling z = 5) seen from a LiDAR that
// yaws at `rate` and moves at `v` (world frame) while it spins: each point is measured in the
// sensor frame of its own firing time.
struct Spin {
  double rate = 2.0;           // body yaw rate (rad/s)
  Eigen::Vector3d v{3, 1, 0};  // world velocity of the body (= body frame at t = 0)
  Eigen::Isometry3d T_body_lidar = [] {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() =
        Eigen::AngleAxisd(0.5236, Eigen::Vector3d::UnitY()).toRotationMatrix();  // pitched 30 deg
    T.translation() = Eigen::Vector3d(0.05, 0, 0.1);
    return T;
  }();
  Eigen::Isometry3d Body(double t) const {  // world (= body at 0) <- body(t)
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(rate * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = v * t;
    return T;
  }
};

double HitRoom(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = 1e9;
  const double bounds[3][2] = {{-10, 10}, {-8, 8}, {-3, 5}};
  for (int a = 0; a < 3; ++a) {
    for (double wall : bounds[a]) {
      if (std::abs(d[a]) < 1e-12) continue;
      const double t = (wall - o[a]) / d[a];
      if (t > 0) best = std::min(best, t);
    }
  }
  return best;
}

TEST(Deskew, ASpinningMovingScanLandsOnTheStaticRoom) {
  const Spin spin;
  msgs::LidarScan scan;
  scan.stamp_ns = 5'000'000'000;
  std::vector<Eigen::Vector3d> truth;  // each point in the LiDAR frame at the stamp
  const Eigen::Isometry3d world_lidar0 = spin.Body(0) * spin.T_body_lidar;
  for (int k = 0; k < 1800; ++k) {
    const double t = k * 0.1 / 1800, az = 2 * M_PI * k / 1800;
    const Eigen::Isometry3d world_lidar = spin.Body(t) * spin.T_body_lidar;
    for (double el : {-0.3, -0.1, 0.1, 0.25}) {
      const Eigen::Vector3d d_lidar(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                    std::sin(el));
      const Eigen::Vector3d o = world_lidar.translation(), d = world_lidar.linear() * d_lidar;
      const Eigen::Vector3d p_world = o + HitRoom(o, d) * d;
      const Eigen::Vector3d p = world_lidar.inverse() * p_world;
      scan.points.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()),
                             static_cast<float>(p.z()), 50, 0, static_cast<float>(t)});
      truth.push_back(world_lidar0.inverse() * p_world);
    }
  }
  // The IMU at 400 Hz from before the scan to after it: the body rate (no bias here but a known
  // one).
  const Eigen::Vector3d bias(0.01, -0.02, 0.03);
  std::vector<msgs::ImuSample> imu;
  for (int k = -4; k < 50; ++k) {
    msgs::ImuSample s;
    s.stamp_ns = scan.stamp_ns + k * 2'500'000;
    s.gyro_radps = Eigen::Vector3d(0, 0, spin.rate) + bias;
    imu.push_back(s);
  }
  const ScanMotion motion(imu, scan.stamp_ns, 0.1, bias, spin.v, spin.T_body_lidar);
  EXPECT_TRUE(motion.covered());
  DeskewStats stats;
  const msgs::LidarScan deskewed = Deskew(scan, motion, &stats);
  ASSERT_EQ(deskewed.points.size(), truth.size());
  EXPECT_EQ(stats.points, static_cast<int>(truth.size()));
  double worst = 0, raw_worst = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const auto& p = deskewed.points[i];
    worst = std::max(worst, (Eigen::Vector3d(p.x, p.y, p.z) - truth[i]).norm());
    const auto& r = scan.points[i];
    raw_worst = std::max(raw_worst, (Eigen::Vector3d(r.x, r.y, r.z) - truth[i]).norm());
  }
  EXPECT_LT(worst, 1e-4);     // float coordinates
  EXPECT_GT(raw_worst, 1.0);  // 11 degrees of yaw over the scan, 10 m away: over a metre
}

TEST(Deskew, DropsNonFinitePointsAndSaysWhenTheImuDoesNotCoverTheScan) {
  msgs::LidarScan scan;
  scan.stamp_ns = 1'000'000'000;
  scan.points.push_back({1, 2, 3, 0, 0, 0.05f});
  scan.points.push_back({NAN, 2, 3, 0, 0, 0.05f});
  std::vector<msgs::ImuSample> imu(3);
  for (int k = 0; k < 3; ++k)
    imu[k].stamp_ns = scan.stamp_ns + k * 2'500'000;  // only 5 ms of the 100
  const ScanMotion motion(imu, scan.stamp_ns, 0.1, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                          Eigen::Isometry3d::Identity());
  EXPECT_FALSE(motion.covered());
  DeskewStats stats;
  const msgs::LidarScan d = Deskew(scan, motion, &stats);
  EXPECT_EQ(d.points.size(), 1u);
  EXPECT_EQ(stats.dropped, 1);
  EXPECT_FLOAT_EQ(d.points[0].x, 1.0f);  // still: nothing moves
}

}  // namespace
}  // namespace sylva::lio
