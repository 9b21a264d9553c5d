#include "system/graph/factors.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "system/graph/backend.hpp"
#include "system/lio/so3.hpp"

namespace sylva::graph {
namespace {

// A body turning about z at w while accelerating at a (world): exact specific force and rate.
struct Motion {
  double w = 0.3;
  Eigen::Vector3d a = Eigen::Vector3d(0.4, -0.2, 0.1);
  Eigen::Vector3d v0 = Eigen::Vector3d(1.0, 0.5, 0.0);
  // A tilted start, then a constant body rate about z: R(t) = R0 Exp(w t z).
  Eigen::Matrix3d R(double t) const {
    return lio::Exp(Eigen::Vector3d(0.1, -0.05, 0.2)) * lio::Exp(Eigen::Vector3d(0, 0, w * t));
  }
  Eigen::Vector3d p(double t) const { return v0 * t + 0.5 * a * t * t; }
  Eigen::Vector3d v(double t) const { return v0 + a * t; }
};

lio::ImuPreintegration Integrate(const Motion& m, double t0, double t1, double rate = 1000) {
  lio::ImuPreintegration pre(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const double dt = 1.0 / rate;
  for (double t = t0; t < t1 - 1e-12; t += dt) {
    // Mid-interval samples: first-order exact for this motion.
    const double tm = t + dt / 2;
    const Eigen::Vector3d f = m.R(tm).transpose() * (m.a - lio::GravityVector());
    pre.Integrate(f, Eigen::Vector3d(0, 0, m.w), dt);
  }
  return pre;
}

// The factor with the back end's default floors.
ceres::CostFunction* DefaultImuFactor(const lio::ImuPreintegration& pre,
                                      double min_sigma_rad = ImuFactorConfig{}.min_sigma_rad) {
  const ImuFactorConfig c;
  return ImuFactor::Create(pre, min_sigma_rad, c.min_sigma_v, c.min_sigma_m);
}

void Pack(const Eigen::Matrix3d& R, double* q) {
  const Eigen::Quaterniond Q(R);
  q[0] = Q.x(), q[1] = Q.y(), q[2] = Q.z(), q[3] = Q.w();
}

TEST(ImuFactor, NearZeroAtTheTrueStatesAndLargeWhenVelocityIsWrong) {
  const Motion m;
  const lio::ImuPreintegration pre = Integrate(m, 0, 0.5);
  std::unique_ptr<ceres::CostFunction> cost(DefaultImuFactor(pre));
  double qi[4], qj[4], z[3] = {0, 0, 0};
  Pack(m.R(0), qi);
  Pack(m.R(0.5), qj);
  Eigen::Vector3d pi = m.p(0), pj = m.p(0.5), vi = m.v(0), vj = m.v(0.5);
  const double* params[10] = {qi, pi.data(), vi.data(), z, z, qj, pj.data(), vj.data(), z, z};
  Eigen::Matrix<double, 15, 1> r;
  ASSERT_TRUE(cost->Evaluate(params, r.data(), nullptr));
  EXPECT_LT(r.head<9>().cwiseAbs().maxCoeff(), 1.0) << r.transpose();  // within one sigma
  EXPECT_EQ(r.tail<6>().norm(), 0.0);
  vj += Eigen::Vector3d(0.5, 0, 0);
  ASSERT_TRUE(cost->Evaluate(params, r.data(), nullptr));
  EXPECT_GT(r.head<9>().norm(), 10.0);  // 0.5 m/s off is many sigmas
}

// The rotation floor is what a rotation error is weighed against: four times the floor, about
// a quarter of the whitened residual, while the velocity's stays.
TEST(ImuFactor, TheRotationFloorSetsTheRotationWeight) {
  const Motion m;
  const lio::ImuPreintegration pre = Integrate(m, 0, 0.5);
  double qi[4], qj[4], z[3] = {0, 0, 0};
  Pack(m.R(0), qi);
  Pack(m.R(0.5) * lio::Exp(Eigen::Vector3d(0, 0, 5e-3)), qj);  // 5 mrad off in yaw
  Eigen::Vector3d pi = m.p(0), pj = m.p(0.5), vi = m.v(0), vj = m.v(0.5);
  const double* params[10] = {qi, pi.data(), vi.data(), z, z, qj, pj.data(), vj.data(), z, z};
  Eigen::Matrix<double, 15, 1> tight, loose;
  std::unique_ptr<ceres::CostFunction> a(DefaultImuFactor(pre, 5e-4));
  std::unique_ptr<ceres::CostFunction> b(DefaultImuFactor(pre, 2e-3));
  ASSERT_TRUE(a->Evaluate(params, tight.data(), nullptr));
  ASSERT_TRUE(b->Evaluate(params, loose.data(), nullptr));
  EXPECT_GT(tight.head<9>().norm(), 8.0);  // 5 mrad against a 0.5 mrad floor: about 10 sigmas
  EXPECT_NEAR(loose.head<9>().norm() / tight.head<9>().norm(), 0.25, 0.03);
}

TEST(ImuFactor, JacobiansAreFinite) {
  const Motion m;
  std::unique_ptr<ceres::CostFunction> cost(DefaultImuFactor(Integrate(m, 0, 0.3)));
  double qi[4], qj[4], z[3] = {0, 0, 0};
  Pack(m.R(0), qi);
  Pack(m.R(0.3), qj);
  Eigen::Vector3d pi = m.p(0), pj = m.p(0.3), vi = m.v(0), vj = m.v(0.3);
  const double* params[10] = {qi, pi.data(), vi.data(), z, z, qj, pj.data(), vj.data(), z, z};
  double r[15];
  std::vector<std::vector<double>> J;
  std::vector<double*> Jp;
  for (int sz : cost->parameter_block_sizes()) J.emplace_back(15 * sz);
  for (auto& j : J) Jp.push_back(j.data());
  ASSERT_TRUE(cost->Evaluate(params, r, Jp.data()));
  for (const auto& j : J)
    for (double x : j) ASSERT_TRUE(std::isfinite(x));
}

TEST(BetweenFactor, ZeroAtTheMeasuredMotionAndScaledBySigma) {
  Eigen::Isometry3d Ti = Eigen::Isometry3d::Identity(), Tj = Eigen::Isometry3d::Identity();
  Ti.linear() = lio::Exp(Eigen::Vector3d(0.1, 0.2, 0.3));
  Ti.translation() = Eigen::Vector3d(1, 2, 3);
  Tj.linear() = lio::Exp(Eigen::Vector3d(-0.2, 0.1, 1.3));
  Tj.translation() = Eigen::Vector3d(2, 1, 3.5);
  Eigen::Matrix<double, 6, 1> sigma;
  sigma << 0.01, 0.01, 0.01, 0.1, 0.1, 0.1;
  std::unique_ptr<ceres::CostFunction> cost(BetweenFactor::Create(Ti.inverse() * Tj, sigma));
  double qi[4], qj[4];
  Pack(Ti.linear(), qi);
  Pack(Tj.linear(), qj);
  Eigen::Vector3d pi = Ti.translation(), pj = Tj.translation();
  const double* params[4] = {qi, pi.data(), qj, pj.data()};
  Eigen::Matrix<double, 6, 1> r;
  ASSERT_TRUE(cost->Evaluate(params, r.data(), nullptr));
  EXPECT_LT(r.norm(), 1e-9);
  pj += Ti.linear() * Eigen::Vector3d(0.05, 0, 0);  // 5 cm along i's x: half a sigma
  ASSERT_TRUE(cost->Evaluate(params, r.data(), nullptr));
  EXPECT_NEAR(r[3], 0.5, 1e-9);
  EXPECT_NEAR(r.head<3>().norm(), 0, 1e-9);
}

TEST(BetweenFactor, RegistrationInformationWeighsWeakDirectionsLess) {
  // A registration that saw x well, y ten times less, z not at all (unit-weight Hessian, residual
  // sigma 0.1 m), rotation well; keyframe j yawed by 90 degrees (world x is its -y).
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  H.topLeftCorner<3, 3>() = 1e6 * Eigen::Matrix3d::Identity();
  H(3, 3) = 1e4, H(4, 4) = 1e2, H(5, 5) = 0;
  const Eigen::Matrix3d Rj = lio::Exp(Eigen::Vector3d(0, 0, M_PI / 2));
  Eigen::Matrix<double, 6, 1> floor;
  floor << 2e-3, 2e-3, 2e-3, 0.02, 0.02, 0.02;
  const Eigen::Matrix<double, 6, 6> L = RegistrationSqrtInformation(H, 0.1, Rj, floor);
  const Eigen::Matrix<double, 6, 6> cov = (L.transpose() * L).inverse();
  // World x (j's -y): sigma from 0.1 / sqrt(1e4) = 1 mm plus the 2 cm floor.
  EXPECT_NEAR(std::sqrt(cov(4, 4)), std::hypot(1e-3, 0.02), 1e-6);
  // World y (j's x): 0.1 / sqrt(100) = 1 cm with the floor.
  EXPECT_NEAR(std::sqrt(cov(3, 3)), std::hypot(0.01, 0.02), 1e-6);
  // World z unseen: essentially free (the 1e-6 eigenvalue floor: 100 m).
  EXPECT_GT(std::sqrt(cov(5, 5)), 10.0);
  // Rotation: the floor dominates.
  EXPECT_NEAR(std::sqrt(cov(0, 0)), std::hypot(1e-4, 2e-3), 1e-7);

  // The factor with that information whitens like the diagonal one would.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  std::unique_ptr<ceres::CostFunction> cost(BetweenFactor::Create(T, L));
  double q[4] = {0, 0, 0, 1};
  Eigen::Vector3d pi = Eigen::Vector3d::Zero(), pj(0, 0.05, 0);  // 5 cm along i's y (= j's x here)
  const double* params[4] = {q, pi.data(), q, pj.data()};
  Eigen::Matrix<double, 6, 1> r;
  ASSERT_TRUE(cost->Evaluate(params, r.data(), nullptr));
  EXPECT_NEAR(r.squaredNorm(), 0.05 * 0.05 * (L.transpose() * L)(4, 4), 1e-9);
}

TEST(GpsFactor, AppliesTheYawAlignmentAndTheAntennaLeverArm) {
  // World rotated 90 deg from ENU: world x is north.
  const Eigen::Vector3d antenna(0, 0, 0.25);
  double q[4] = {0, 0, 0, 1}, p[3] = {10, 0, 5}, align[4] = {M_PI / 2, 100, 200, 3};
  // ENU of the antenna: Rz(90) (10, 0, 5.25) + (100, 200, 3) = (100, 210, 8.25).
  std::unique_ptr<ceres::CostFunction> cost(
      GpsFactor::Create(Eigen::Vector3d(100, 210, 8.25), Eigen::Vector3d(1, 1, 2), antenna));
  const double* params[3] = {q, p, align};
  double r[3];
  ASSERT_TRUE(cost->Evaluate(params, r, nullptr));
  EXPECT_NEAR(r[0], 0, 1e-9);
  EXPECT_NEAR(r[1], 0, 1e-9);
  EXPECT_NEAR(r[2], 0, 1e-9);
  p[2] = 7;  // 2 m higher: one sigma up
  ASSERT_TRUE(cost->Evaluate(params, r, nullptr));
  EXPECT_NEAR(r[2], 1.0, 1e-9);
}

}  // namespace
}  // namespace sylva::graph
