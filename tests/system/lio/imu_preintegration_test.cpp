#include "system/lio/imu_preintegration.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "numeric_jacobian.hpp"
#include "system/lio/so3.hpp"

namespace sylva::lio {
namespace {

// A smooth, turning, climbing flight: position and orientation in closed form.
NavState TrueState(double t) {
  NavState s;
  s.p = Eigen::Vector3d(5 * std::sin(0.5 * t), 3 * std::cos(0.4 * t), 0.3 * t * t);
  s.v = Eigen::Vector3d(2.5 * std::cos(0.5 * t), -1.2 * std::sin(0.4 * t), 0.6 * t);
  s.R = (Eigen::AngleAxisd(0.8 * t, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(0.2 * std::sin(t), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(0.1 * std::cos(2 * t), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
  return s;
}
Eigen::Vector3d TrueAcceleration(double t) {
  return {-1.25 * std::sin(0.5 * t), -0.48 * std::cos(0.4 * t), 0.6};
}

struct Sample {
  Eigen::Vector3d accel, gyro;
};

// What an ideal IMU reads over [t, t + dt]: the mean body rate, and the specific force at t.
std::vector<Sample> IdealImu(double t0, double seconds, double dt,
                             const Eigen::Vector3d& bg = Eigen::Vector3d::Zero(),
                             const Eigen::Vector3d& ba = Eigen::Vector3d::Zero()) {
  std::vector<Sample> out;
  for (int k = 0; k < static_cast<int>(std::lround(seconds / dt)); ++k) {
    const double t = t0 + k * dt;
    const NavState a = TrueState(t), b = TrueState(t + dt);
    out.push_back({a.R.transpose() * (TrueAcceleration(t) - GravityVector()) + ba,
                   Log(a.R.transpose() * b.R) / dt + bg});
  }
  return out;
}

ImuPreintegration Integrated(const std::vector<Sample>& samples, double dt,
                             const Eigen::Vector3d& bg, const Eigen::Vector3d& ba) {
  ImuPreintegration pre(bg, ba);
  for (const Sample& s : samples) EXPECT_TRUE(pre.Integrate(s.accel, s.gyro, dt));
  return pre;
}

TEST(ImuPreintegration, PredictsTheStateOfAKnownTrajectory) {
  const double dt = 1e-3, t0 = 2.0, seconds = 1.0;
  const Eigen::Vector3d bg(0.01, -0.02, 0.005), ba(0.1, 0.05, -0.2);
  const ImuPreintegration pre = Integrated(IdealImu(t0, seconds, dt, bg, ba), dt, bg, ba);
  EXPECT_NEAR(pre.dt(), seconds, 1e-12);
  EXPECT_EQ(pre.samples(), 1000);
  const NavState i = TrueState(t0), j = TrueState(t0 + seconds);
  const NavState predicted = pre.Predict(i, bg, ba, GravityVector());
  // Rotation: exact (the samples are the mean rates). Velocity and position: Euler's O(dt) error.
  EXPECT_LT(Log(predicted.R.transpose() * j.R).norm(), 1e-9);
  EXPECT_LT((predicted.v - j.v).norm(), 0.01);
  EXPECT_LT((predicted.p - j.p).norm(), 0.005);
  // Halving the step halves the error: it is the integration's, not the equations'.
  const ImuPreintegration fine = Integrated(IdealImu(t0, seconds, dt / 2, bg, ba), dt / 2, bg, ba);
  const double e1 = (predicted.v - j.v).norm(),
               e2 = (fine.Predict(i, bg, ba, GravityVector()).v - j.v).norm();
  EXPECT_NEAR(e2 / e1, 0.5, 0.05);
  // The residuals of T-Eq. 4.17-4.19 vanish at the truth (to the same order).
  const Vector9d r = pre.Residual(i, j, bg, ba, GravityVector());
  EXPECT_LT(r.head<3>().norm(), 1e-9);
  EXPECT_LT(r.segment<3>(3).norm(), 0.01);
  EXPECT_LT(r.tail<3>().norm(), 0.005);
}

TEST(ImuPreintegration, BiasJacobiansMatchFiniteDifferencesOfReintegration) {
  const double dt = 2.5e-3;  // 400 Hz, the VN-200's rate
  const std::vector<Sample> samples = IdealImu(1.0, 0.8, dt);
  const Eigen::Vector3d bg(0.003, 0.001, -0.002), ba(0.05, -0.02, 0.03);
  const ImuPreintegration base = Integrated(samples, dt, bg, ba);
  // Increments as functions of the 6 biases (gyro, accel), re-integrated from scratch.
  const auto increments = [&](const Eigen::VectorXd& b) -> Eigen::VectorXd {
    const ImuPreintegration p = Integrated(samples, dt, b.head<3>(), b.tail<3>());
    Eigen::VectorXd out(9);
    out << Log(base.delta_R().transpose() * p.delta_R()), p.delta_v(), p.delta_p();
    return out;
  };
  Eigen::VectorXd b0(6);
  b0 << bg, ba;
  const Eigen::MatrixXd numeric = testing::NumericJacobian(increments, b0, 1e-5);
  Eigen::MatrixXd analytic = Eigen::MatrixXd::Zero(9, 6);
  analytic.block<3, 3>(0, 0) = base.dR_dbg();
  analytic.block<3, 3>(3, 0) = base.dv_dbg();
  analytic.block<3, 3>(3, 3) = base.dv_dba();
  analytic.block<3, 3>(6, 0) = base.dp_dbg();
  analytic.block<3, 3>(6, 3) = base.dp_dba();
  EXPECT_LT(testing::RelativeError(numeric, analytic), 1e-4) << "numeric\n"
                                                             << numeric << "\nanalytic\n"
                                                             << analytic;
  // First-order correction for a small bias change agrees with integrating again.
  const Eigen::Vector3d bg2 = bg + Eigen::Vector3d(1e-3, -2e-3, 1e-3),
                        ba2 = ba + Eigen::Vector3d(0.02, 0.01, -0.03);
  const ImuPreintegration again = Integrated(samples, dt, bg2, ba2);
  EXPECT_LT(Log(base.CorrectedDeltaR(bg2).transpose() * again.delta_R()).norm(), 1e-5);
  EXPECT_LT((base.CorrectedDeltaV(bg2, ba2) - again.delta_v()).norm(), 1e-4);
  EXPECT_LT((base.CorrectedDeltaP(bg2, ba2) - again.delta_p()).norm(), 1e-4);
}

TEST(ImuPreintegration, CovarianceFollowsTheNoiseDensities) {
  // A still IMU: the rotation error is a gyro random walk (variance N_g^2 T), the velocity an
  // accelerometer random walk (N_a^2 T) and the position its integral (N_a^2 T^3 / 3).
  ImuNoise noise;
  ImuPreintegration pre(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), noise);
  const double dt = 2.5e-3, T = 2.0;
  for (int k = 0; k < static_cast<int>(T / dt); ++k)
    pre.Integrate(-GravityVector(), Eigen::Vector3d::Zero(), dt);
  const Matrix9d& P = pre.covariance();
  EXPECT_LT((P - P.transpose()).norm(), 1e-18);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix9d>(P).eigenvalues().minCoeff(), 0.0);
  const double ng2 = noise.gyro_noise_density * noise.gyro_noise_density,
               na2 = noise.accel_noise_density * noise.accel_noise_density;
  EXPECT_NEAR(P(2, 2), ng2 * T, 1e-3 * ng2 * T);  // yaw: gravity does not couple it
  EXPECT_GT(P(0, 0), ng2 * T * 0.999);
  // Horizontal velocity and position also gain the tilt error times gravity.
  EXPECT_NEAR(P(5, 5), na2 * T, 0.01 * na2 * T);  // vertical velocity
  EXPECT_NEAR(P(8, 8), na2 * T * T * T / 3, 0.01 * na2 * T * T * T / 3);
  EXPECT_GT(P(3, 3), na2 * T);
  EXPECT_NEAR(pre.gyro_bias_variance(), noise.gyro_random_walk * noise.gyro_random_walk * T, 1e-15);
}

TEST(ImuPreintegration, RefusesSamplesThatAreNotFinite) {
  ImuPreintegration pre(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_FALSE(pre.Integrate(Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d::Zero(), 0.0025));
  EXPECT_FALSE(pre.Integrate(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0));
  EXPECT_EQ(pre.samples(), 0);
  EXPECT_TRUE(pre.delta_v().allFinite());
}

}  // namespace
}  // namespace sylva::lio
