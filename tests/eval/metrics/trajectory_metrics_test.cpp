#include "eval/metrics/trajectory_metrics.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "eval/config/config_error.hpp"
#include "random/rng.hpp"

namespace sylva::eval {
namespace {

// A level lawn-mower-like path: 10 Hz, along x at 2 m/s, turning through y every 20 s.
std::vector<TumPose> Truth(double seconds = 120) {
  std::vector<TumPose> t;
  for (int i = 0; i <= static_cast<int>(seconds * 10); ++i) {
    const double s = i / 10.0, phase = std::fmod(s, 40.0);
    TumPose p;
    p.t_s = 100 + s;
    const double x = phase < 20 ? 2 * phase : 2 * (40 - phase);
    p.p = Eigen::Vector3d(x, 3.0 * std::floor(s / 20), 30 + 0.5 * std::sin(0.1 * s));
    p.q = Eigen::Quaterniond(Eigen::AngleAxisd(phase < 20 ? 0.0 : M_PI, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.1 * std::sin(0.3 * s), Eigen::Vector3d::UnitX()));
    t.push_back(p);
  }
  return t;
}

// The same poses seen in another frame: est = T * truth (scale s).
std::vector<TumPose> Transformed(const std::vector<TumPose>& truth, const Eigen::Matrix3d& R,
                                 const Eigen::Vector3d& t, double s = 1) {
  std::vector<TumPose> out = truth;
  for (TumPose& p : out) {
    p.p = s * R * p.p + t;
    p.q = Eigen::Quaterniond(R * p.q.toRotationMatrix());
  }
  return out;
}

ScoreConfig With(Alignment a) {
  ScoreConfig c;
  c.align = a;
  return c;
}

TEST(TrajectoryMetrics, StatisticsOfAHandMadeList) {
  const ErrorStats s = Stats({3, 1, 4, 1, 5});
  EXPECT_EQ(s.count, 5);
  EXPECT_DOUBLE_EQ(s.mean, 2.8);
  EXPECT_DOUBLE_EQ(s.median, 3);
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 5);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(52.0 / 5));
  EXPECT_NEAR(s.std, std::sqrt(52.0 / 5 - 2.8 * 2.8), 1e-12);  // population std (numpy's)
  EXPECT_DOUBLE_EQ(Stats({1, 2, 3, 10}).median, 2.5);
}

TEST(TrajectoryMetrics, HandComputedAbsoluteErrorWithoutAlignment) {
  // Four poses 1 m apart; the estimate 0.1 m off sideways, alternately left and right, and
  // the last one also turned by 3 degrees.
  std::vector<TumPose> gt(4), est(4);
  for (int i = 0; i < 4; ++i) {
    gt[i].t_s = est[i].t_s = i;
    gt[i].p = Eigen::Vector3d(i, 0, 0);
    est[i].p = Eigen::Vector3d(i, i % 2 ? -0.1 : 0.1, 0);
  }
  est[3].q = Eigen::Quaterniond(Eigen::AngleAxisd(3 * M_PI / 180, Eigen::Vector3d::UnitZ()));
  ScoreConfig c = With(Alignment::kNone);
  c.rpe_deltas_m = {1};
  const TrajectoryScore s = ScoreTrajectory(gt, est, c);
  EXPECT_EQ(s.matched, 4);
  EXPECT_NEAR(s.ate_trans_m.rmse, 0.1, 1e-12);
  EXPECT_NEAR(s.ate_rot_deg.max, 3.0, 1e-9);
  EXPECT_NEAR(s.ate_rot_deg.rmse, 1.5, 1e-9);  // sqrt(9 / 4)
  EXPECT_NEAR(s.path_length_m, 3.0, 1e-12);
  // RPE over 1 m: three segments, each a 0.2 m sideways jump; the last also turned 3 deg, which
  // adds nothing to its translation (rotation applies after the segment).
  ASSERT_EQ(s.rpe.size(), 1u);
  EXPECT_EQ(s.rpe[0].trans_m.count, 3);
  EXPECT_NEAR(s.rpe[0].trans_m.rmse, 0.2, 1e-12);
  EXPECT_NEAR(s.rpe[0].rot_deg.max, 3.0, 1e-9);
  EXPECT_NEAR(s.rpe[0].trans_pct, 20.0, 1e-9);
}

TEST(TrajectoryMetrics, Se3AlignmentRemovesARigidMotionAndNoneDoesNot) {
  const std::vector<TumPose> gt = Truth();
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const std::vector<TumPose> est = Transformed(gt, R, {5, -3, 2});
  const TrajectoryScore aligned = ScoreTrajectory(gt, est, With(Alignment::kSe3));
  EXPECT_LT(aligned.ate_trans_m.rmse, 1e-6);
  EXPECT_LT(aligned.ate_rot_deg.max, 1e-4);
  EXPECT_NEAR((aligned.R_align * R - Eigen::Matrix3d::Identity()).norm(), 0, 1e-6);
  const TrajectoryScore raw = ScoreTrajectory(gt, est, With(Alignment::kNone));
  EXPECT_GT(raw.ate_trans_m.rmse, 5);
  // Relative errors do not depend on the frame.
  EXPECT_LT(raw.rpe[0].trans_m.max, 1e-6);
  EXPECT_LT(raw.drift_pct, 1e-6);
}

TEST(TrajectoryMetrics, Sim3RecoversTheScaleThatSe3CannotAndYawOnlyTheHeading) {
  const std::vector<TumPose> gt = Truth();
  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(-1.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const std::vector<TumPose> scaled = Transformed(gt, yaw, {1, 2, 3}, 0.8);
  const TrajectoryScore sim3 = ScoreTrajectory(gt, scaled, With(Alignment::kSim3));
  EXPECT_NEAR(sim3.scale, 1 / 0.8, 1e-6);
  EXPECT_LT(sim3.ate_trans_m.rmse, 1e-6);
  EXPECT_GT(ScoreTrajectory(gt, scaled, With(Alignment::kSe3)).ate_trans_m.rmse, 1.0);
  // Yaw-only: a heading and an offset are removed; a roll is not (gravity is observable).
  const std::vector<TumPose> turned = Transformed(gt, yaw, {1, 2, 3});
  EXPECT_LT(ScoreTrajectory(gt, turned, With(Alignment::kYaw)).ate_trans_m.rmse, 1e-6);
  const Eigen::Matrix3d roll = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const std::vector<TumPose> rolled = Transformed(gt, roll * yaw, {1, 2, 3});
  EXPECT_GT(ScoreTrajectory(gt, rolled, With(Alignment::kYaw)).ate_trans_m.rmse, 0.1);
  EXPECT_LT(ScoreTrajectory(gt, rolled, With(Alignment::kSe3)).ate_trans_m.rmse, 1e-6);
}

TEST(TrajectoryMetrics, ScaleDriftShowsInTheRelativeErrorAndTheDrift) {
  // A straight flight with positions 1 % too long: over a 10 m segment the relative error is
  // 0.1 m, the drift 1 %.
  std::vector<TumPose> gt(1201);
  for (int i = 0; i <= 1200; ++i)
    gt[i].t_s = i / 10.0, gt[i].p = Eigen::Vector3d(0.2 * i, 0.1 * i, 20);
  std::vector<TumPose> est = gt;
  for (TumPose& p : est) p.p *= 1.01;
  const TrajectoryScore s = ScoreTrajectory(gt, est, With(Alignment::kNone));
  ASSERT_EQ(s.rpe.size(), 3u);
  EXPECT_NEAR(s.rpe[0].delta_m, 10, 0);
  EXPECT_NEAR(s.rpe[0].trans_pct, 1.0, 1e-6);
  EXPECT_NEAR(s.rpe[2].trans_pct, 1.0, 1e-6);
  EXPECT_NEAR(s.drift_pct, 1.0, 1e-6);
  EXPECT_LT(s.drift_deg_per_m, 1e-6);
}

TEST(TrajectoryMetrics, AssociatesByNearestTimeWithinTheTolerance) {
  const std::vector<TumPose> gt = Truth(30);
  std::vector<TumPose> est;
  for (std::size_t i = 0; i < gt.size(); i += 3) {
    TumPose p = gt[i];
    p.t_s += (i % 2 ? 0.004 : -0.004);  // within 10 ms: matched to the same truth pose
    est.push_back(p);
  }
  TumPose late = gt[5];
  late.t_s += 0.03;  // between two truth poses, 20 ms from the nearest: dropped
  late.p.x() += 100;
  est.insert(est.begin() + 2, late);
  const TrajectoryScore s = ScoreTrajectory(gt, est, With(Alignment::kNone));
  EXPECT_EQ(s.estimated, static_cast<int>(est.size()));
  EXPECT_EQ(s.matched, s.estimated - 1);
  EXPECT_LT(s.ate_trans_m.max, 1e-12);
  EXPECT_THROW(ScoreTrajectory(gt, {gt[0], gt[1]}), ConfigError);  // too few to align
}

TEST(TrajectoryMetrics, NoisyEstimateGivesItsNoiseBack) {
  const std::vector<TumPose> gt = Truth();
  std::vector<TumPose> est = Transformed(
      gt, Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix(), {10, 0, 0});
  random::Rng rng(4, "metrics_test");
  for (TumPose& p : est)
    p.p += Eigen::Vector3d(rng.Normal(0, 0.05), rng.Normal(0, 0.05), rng.Normal(0, 0.05));
  const TrajectoryScore s = ScoreTrajectory(gt, est);
  EXPECT_NEAR(s.ate_trans_m.rmse, 0.05 * std::sqrt(3.0), 0.005);  // 3-D noise of 5 cm per axis
  const nlohmann::json j = nlohmann::json::parse(ScoreJson(s));
  EXPECT_DOUBLE_EQ(j["ate_trans_m"]["rmse"].get<double>(), s.ate_trans_m.rmse);
  EXPECT_EQ(j["alignment"], "se3");
  EXPECT_EQ(j["rpe"].size(), 3u);
  EXPECT_NE(FormatScore(s).find("ATE translation"), std::string::npos);
  EXPECT_EQ(ParseAlignment("sim3", "--align"), Alignment::kSim3);
  EXPECT_THROW(ParseAlignment("affine", "--align"), ConfigError);
}

}  // namespace
}  // namespace sylva::eval
