#include "system/graph/backend.hpp"

#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>

#include "random/rng.hpp"
#include "sim/sensors/imu.hpp"
#include "sim/sensors/lidar.hpp"
#include "system/lio/features.hpp"
#include "system/lio/scan_matcher.hpp"
#include "system/lio/so3.hpp"
#include "tests/sim/test_forests.hpp"

namespace sylva::graph {
namespace {

// A figure-of-eight at 1.5 m/s with a gentle climb and yaw, exact derivatives (1 kHz).
sim::Trajectory Eight(double seconds) {
  sim::Trajectory t;
  const double w = 2 * M_PI / 40;  // one lap in 40 s
  for (int i = 0; i <= static_cast<int>(seconds * 1000); ++i) {
    const double s = i * 1e-3;
    sim::BodyState b;
    b.t_ns = i * 1'000'000LL;
    b.p_world_body = Eigen::Vector3d(10 * std::sin(w * s), 5 * std::sin(2 * w * s), 3 + 0.02 * s);
    b.v_world = Eigen::Vector3d(10 * w * std::cos(w * s), 10 * w * std::cos(2 * w * s), 0.02);
    b.a_world =
        Eigen::Vector3d(-10 * w * w * std::sin(w * s), -20 * w * w * std::sin(2 * w * s), 0);
    const double yaw = 0.5 * std::sin(w * s), rate = 0.5 * w * std::cos(w * s);
    b.q_world_body = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    b.omega_body = Eigen::Vector3d(0, 0, rate);
    b.alpha_body = Eigen::Vector3d(0, 0, -0.5 * w * w * std::sin(w * s));
    t.push_back(b);
  }
  return t;
}

Eigen::Isometry3d Pose(const sim::BodyState& b) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = b.q_world_body.toRotationMatrix();
  T.translation() = b.p_world_body;
  return T;
}

// Feeds the IMU and keyframes every `every_s` whose front-end poses are the truth composed with
// `drift(t)` (a slowly growing error); returns the backend's final estimates.
struct Fed {
  std::vector<Eigen::Isometry3d> truth, estimate;
};

template <class Drift>
Fed Feed(Backend* b, const sim::Trajectory& truth, const std::vector<msgs::ImuSample>& imu,
         double every_s, Drift drift, const std::vector<msgs::GnssFix>& gnss = {}) {
  Fed out;
  std::size_t next_imu = 0, next_gnss = 0;
  const int step = static_cast<int>(every_s * 1000);
  for (std::size_t i = 0; i < truth.size(); i += step) {
    const msgs::TimeNs t = truth[i].t_ns;
    while (next_imu < imu.size() && imu[next_imu].stamp_ns <= t + 100'000'000)
      b->AddImu(imu[next_imu++]);
    while (next_gnss < gnss.size() && gnss[next_gnss].stamp_ns <= t + 100'000'000)
      b->AddGnss(gnss[next_gnss++]);
    KeyframeInput in;
    in.stamp_ns = t;
    in.T_world_body = drift(msgs::NsToSeconds(t)) * Pose(truth[i]);
    in.v_world = truth[i].v_world;
    b->AddKeyframe(in);
    out.truth.push_back(Pose(truth[i]));
  }
  out.estimate = b->Poses();
  return out;
}

double MaxError(const Fed& f) {
  double e = 0;
  for (std::size_t k = 0; k < f.truth.size(); ++k)
    e = std::max(e, (f.truth[k].translation() - f.estimate[k].translation()).norm());
  return e;
}

// RMS position error after the best yaw + translation fit (the 4 degrees of freedom neither GPS
// nor gravity pins in the stack's world frame).
double AlignedRmse(const Fed& f) {
  Eigen::Vector3d ma = Eigen::Vector3d::Zero(), mb = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < f.truth.size(); ++k)
    ma += f.estimate[k].translation(), mb += f.truth[k].translation();
  ma /= f.truth.size(), mb /= f.truth.size();
  double sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < f.truth.size(); ++k) {
    const Eigen::Vector3d a = f.estimate[k].translation() - ma, b = f.truth[k].translation() - mb;
    sxx += a.x() * b.x() + a.y() * b.y();
    sxy += a.x() * b.y() - a.y() * b.x();
  }
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(std::atan2(sxy, sxx), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  double sum = 0;
  for (std::size_t k = 0; k < f.truth.size(); ++k)
    sum += (R * (f.estimate[k].translation() - ma) + mb - f.truth[k].translation()).squaredNorm();
  return std::sqrt(sum / f.truth.size());
}

Eigen::Isometry3d NoDrift(double) { return Eigen::Isometry3d::Identity(); }

TEST(Backend, ExactOdometryAndASimulatedImuKeepTheTruthAndEstimateTheBiases) {
  const sim::Trajectory truth = Eight(20);
  sim::ImuConfig ic;
  const sim::ImuRecord imu = sim::SimulateImu(truth, ic, 7);
  BackendConfig cfg;
  cfg.loop_closure.enabled = false;
  Backend b(Eigen::Isometry3d::Identity(), cfg);
  const Fed f = Feed(&b, truth, imu.samples, 0.5, NoDrift);
  ASSERT_EQ(f.estimate.size(), f.truth.size());
  EXPECT_LT(MaxError(f), 0.05);
  EXPECT_EQ(b.stats().failed_solves, 0);
  EXPECT_EQ(b.stats().imu_factors, static_cast<int>(f.truth.size()) - 1);
  // The last velocity matches the truth's.
  EXPECT_LT((b.LastVelocity() - truth.back().v_world).norm(), 0.05);
}

// Odometry that drifts: yaw error and a translation error growing with time.
Eigen::Isometry3d Drifting(double t) {
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  D.linear() = lio::Exp(Eigen::Vector3d(0, 0, 0.004 * t));
  D.translation() = Eigen::Vector3d(0.05 * t, -0.03 * t, 0.01 * t);
  return D;
}

// GNSS fixes of the truth (5 Hz, 0.3 m noise) around an origin, in a world frame turned 40 deg
// from east-north-up (the stack's world has an arbitrary yaw).
std::vector<msgs::GnssFix> Fixes(const sim::Trajectory& truth, double yaw) {
  const GeographicLib::LocalCartesian origin(41.2169, -8.5274, 120);
  random::Rng rng(3, "backend_test.gnss");
  std::vector<msgs::GnssFix> out;
  for (std::size_t i = 0; i < truth.size(); i += 200) {
    const Eigen::Vector3d p =
        truth[i].p_world_body + truth[i].q_world_body * Eigen::Vector3d(0, 0, 0.25);
    const Eigen::Vector3d enu =
        Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * p + Eigen::Vector3d(30, -20, 5) +
        Eigen::Vector3d(rng.Normal(0, 0.3), rng.Normal(0, 0.3), rng.Normal(0, 0.3));
    msgs::GnssFix f;
    f.stamp_ns = truth[i].t_ns;
    origin.Reverse(enu.x(), enu.y(), enu.z(), f.latitude_deg, f.longitude_deg, f.altitude_m);
    f.quality = 1;
    f.satellites = 9;
    f.hdop = 0.9;
    f.sigma_enu_m = Eigen::Vector3d(0.3, 0.3, 0.5);
    out.push_back(f);
  }
  return out;
}

TEST(Backend, GpsFactorsPullADriftedGraphBack) {
  const sim::Trajectory truth = Eight(40);
  const sim::ImuRecord imu = sim::SimulateImu(truth, sim::ImuConfig{}, 7);
  const std::vector<msgs::GnssFix> gnss = Fixes(truth, 40 * M_PI / 180);
  BackendConfig cfg;
  cfg.loop_closure.enabled = false;
  cfg.gps.enabled = false;
  cfg.gps.always = true;                // a factor at every keyframe (the gate has its own test)
  cfg.odometry_factors.sigma_m = 0.05;  // sigmas that own up to this much drift
  cfg.odometry_factors.sigma_rad = 0.004;
  Backend without(Eigen::Isometry3d::Identity(), cfg);
  const Fed a = Feed(&without, truth, imu.samples, 0.5, Drifting, gnss);
  cfg.gps.enabled = true;
  Backend with(Eigen::Isometry3d::Identity(), cfg);
  const Fed b = Feed(&with, truth, imu.samples, 0.5, Drifting, gnss);
  // The drift bends the path: no yaw and shift undo it without GPS; with GPS the shape is right.
  EXPECT_GT(AlignedRmse(a), 0.5);
  EXPECT_TRUE(with.stats().gps_aligned);
  EXPECT_EQ(with.stats().failed_solves, 0);
  EXPECT_GT(with.stats().gps_factors, 40);
  EXPECT_LT(AlignedRmse(b), 0.25);
  EXPECT_LT(AlignedRmse(b), 0.3 * AlignedRmse(a));
}

// The GPS gate: a fix goes in only when the keyframe's position variance, propagated along the
// odometry since the last GPS factor, exceeds the fix's; degenerate registrations grow it faster.
int GpsFactorsWith(bool degenerate) {
  const sim::Trajectory truth = Eight(80);
  const sim::ImuRecord imu = sim::SimulateImu(truth, sim::ImuConfig{}, 7);
  const std::vector<msgs::GnssFix> gnss = Fixes(truth, 0.3);
  BackendConfig cfg;
  cfg.loop_closure.enabled = false;
  Backend b(Eigen::Isometry3d::Identity(), cfg);
  std::size_t next_imu = 0, next_gnss = 0;
  for (std::size_t i = 0; i < truth.size(); i += 500) {
    const msgs::TimeNs t = truth[i].t_ns;
    while (next_imu < imu.samples.size() && imu.samples[next_imu].stamp_ns <= t + 100'000'000)
      b.AddImu(imu.samples[next_imu++]);
    while (next_gnss < gnss.size() && gnss[next_gnss].stamp_ns <= t + 100'000'000)
      b.AddGnss(gnss[next_gnss++]);
    KeyframeInput in;
    in.stamp_ns = t;
    in.T_world_body = Pose(truth[i]);
    in.degenerate = degenerate;
    b.AddKeyframe(in);
  }
  return b.stats().gps_factors;
}

TEST(Backend, GpsFactorsGoInWhenThePositionCovarianceExceedsTheFixes) {
  const int good = GpsFactorsWith(false), degenerate = GpsFactorsWith(true);
  // 160 keyframes; the first ~50 factors go in at once when the fixes span 20 m (~25 s), after
  // which good odometry needs almost none and degenerate odometry one every few keyframes.
  EXPECT_LT(good, 70);
  EXPECT_GT(degenerate, good + 10);
}

TEST(Backend, BadGnssAndImuAreCountedNotUsed) {
  Backend b(Eigen::Isometry3d::Identity());
  msgs::GnssFix nan_fix;
  nan_fix.stamp_ns = 1;
  nan_fix.quality = 1;
  nan_fix.satellites = 8;
  nan_fix.latitude_deg = std::nan("");
  b.AddGnss(nan_fix);
  msgs::GnssFix no_fix;
  no_fix.stamp_ns = 2;
  b.AddGnss(no_fix);  // quality 0
  msgs::ImuSample s;
  s.stamp_ns = 5;
  s.accel_mps2 = Eigen::Vector3d(0, 0, std::numeric_limits<double>::infinity());
  b.AddImu(s);
  EXPECT_EQ(b.stats().gnss_fixes, 2);
  EXPECT_EQ(b.stats().gnss_rejected, 2);
  EXPECT_EQ(b.stats().imu_rejected, 1);
  KeyframeInput in;
  in.stamp_ns = 10;
  in.T_world_body.translation() = Eigen::Vector3d(std::nan(""), 0, 0);
  b.AddKeyframe(in);  // refused: a non-finite pose never enters the graph
  EXPECT_TRUE(b.Poses().empty());
}

// A stand of trunks and crowns around a 6 m circle flown twice at 1 m/s, 2 m up.
scenes::Forest Ring() {
  scenes::Forest f = sim::testing::FlatForest(80);
  random::Rng rng(9, "backend_test.ring");
  for (int i = 0; i < 220; ++i) {
    const double x = rng.Uniform(-35, 35), y = rng.Uniform(-35, 35), r = std::hypot(x, y);
    if (r > 4.5 && r < 7.5) continue;  // the flown ring stays clear
    const double h = rng.Uniform(6, 14);
    sim::testing::AddTrunk(&f, x, y, rng.Uniform(0.1, 0.3), h);
    sim::testing::AddEllipsoid(&f, {x, y, h}, {1.5, 1.5, 1.2});
  }
  return f;
}

sim::Trajectory Circle(double seconds) {
  sim::Trajectory t;
  const double R = 6, w = 1.0 / R;  // 1 m/s
  for (int i = 0; i <= static_cast<int>(seconds * 1000); ++i) {
    const double s = i * 1e-3;
    sim::BodyState b;
    b.t_ns = i * 1'000'000LL;
    b.p_world_body = Eigen::Vector3d(R * std::cos(w * s), R * std::sin(w * s), 2);
    b.v_world = Eigen::Vector3d(-R * w * std::sin(w * s), R * w * std::cos(w * s), 0);
    b.a_world = -w * w * Eigen::Vector3d(b.p_world_body.x(), b.p_world_body.y(), 0);
    b.q_world_body =
        Eigen::Quaterniond(Eigen::AngleAxisd(w * s + M_PI / 2, Eigen::Vector3d::UnitZ()));
    b.omega_body = Eigen::Vector3d(0, 0, w);
    t.push_back(b);
  }
  return t;
}

// Keyframes every second with the features of a simulated scan there and drifting odometry.
double LastErrorWithLoopClosure(bool loop_closure, int* loops) {
  const sim::World world(Ring(), sim::testing::NoRender());
  const sim::Trajectory truth = Circle(48);
  sim::LidarConfig lc;
  const sim::LidarSimulator lidar(world, lc, 4);
  BackendConfig cfg;
  cfg.imu_factors.enabled = false;
  cfg.gps.enabled = false;
  cfg.loop_closure.enabled = loop_closure;
  Backend b(lc.T_body_lidar, cfg);
  const auto drift = [](double t) {
    Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
    D.linear() = lio::Exp(Eigen::Vector3d(0, 0, 0.001 * t));
    D.translation() = Eigen::Vector3d(0.012 * t, 0.008 * t, 0);
    return D;
  };
  Eigen::Isometry3d last_truth;
  for (int k = 0; k < lidar.ScanCount(truth); k += 10) {
    const sim::LidarFrame frame = lidar.Scan(truth, k);
    lio::ScanFeatures f = lio::ExtractFeatures(frame.scan, lio::FeatureConfig{});
    auto kf = std::make_shared<lio::KeyframeFeatures>();
    kf->edges = lio::VoxelDownsample(f.edges, 0.2);
    kf->planes = lio::VoxelDownsample(f.planes, 0.4);
    KeyframeInput in;
    in.stamp_ns = frame.scan.stamp_ns;
    last_truth = Pose(sim::Interpolate(truth, frame.true_stamp_ns));
    in.T_world_body = drift(msgs::NsToSeconds(in.stamp_ns)) * last_truth;
    in.features = kf;
    b.AddKeyframe(in);
  }
  *loops = b.stats().loop_closures;
  return (b.Poses().back().translation() - last_truth.translation()).norm();
}

TEST(Backend, ALoopClosureRemovesInjectedDrift) {
  int loops_off = 0, loops_on = 0;
  const double off = LastErrorWithLoopClosure(false, &loops_off);
  const double on = LastErrorWithLoopClosure(true, &loops_on);
  EXPECT_EQ(loops_off, 0);
  EXPECT_GT(off, 0.4);  // ~0.5 m of drift by the end
  EXPECT_GE(loops_on, 1);
  EXPECT_LT(on, 0.15);
}

}  // namespace
}  // namespace sylva::graph
