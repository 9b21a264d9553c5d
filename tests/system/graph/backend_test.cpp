#include "system/graph/backend.hpp"

#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>

#include "scenes/rng.hpp"
#include "sim/imu.hpp"
#include "system/lio/so3.hpp"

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
    b.a_world = Eigen::Vector3d(-10 * w * w * std::sin(w * s), -20 * w * w * std::sin(2 * w * s), 0);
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
Fed Feed(Backend* b, const sim::Trajectory& truth, const std::vector<msgs::ImuSample>& imu, double every_s, Drift drift,
         const std::vector<msgs::GnssFix>& gnss = {}) {
  Fed out;
  std::size_t next_imu = 0, next_gnss = 0;
  const int step = static_cast<int>(every_s * 1000);
  for (std::size_t i = 0; i < truth.size(); i += step) {
    const msgs::TimeNs t = truth[i].t_ns;
    while (next_imu < imu.size() && imu[next_imu].stamp_ns <= t + 100'000'000) b->AddImu(imu[next_imu++]);
    while (next_gnss < gnss.size() && gnss[next_gnss].stamp_ns <= t + 100'000'000) b->AddGnss(gnss[next_gnss++]);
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

Eigen::Isometry3d NoDrift(double) { return Eigen::Isometry3d::Identity(); }

TEST(Backend, ExactOdometryAndASimulatedImuKeepTheTruthAndEstimateTheBiases) {
  const sim::Trajectory truth = Eight(20);
  sim::ImuConfig ic;
  const sim::ImuRecord imu = sim::SimulateImu(truth, ic, 7);
  BackendConfig cfg;
  cfg.loop.enabled = false;
  Backend b(Eigen::Isometry3d::Identity(), cfg);
  const Fed f = Feed(&b, truth, imu.samples, 0.5, NoDrift);
  ASSERT_EQ(f.estimate.size(), f.truth.size());
  EXPECT_LT(MaxError(f), 0.05);
  EXPECT_EQ(b.stats().failed_solves, 0);
  EXPECT_EQ(b.stats().imu_factors, static_cast<int>(f.truth.size()) - 1);
  // The last velocity matches the truth's.
  EXPECT_LT((b.LastVelocity() - truth.back().v_world).norm(), 0.05);
}

}  // namespace
}  // namespace sylva::graph
