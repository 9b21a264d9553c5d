#include "sim/sensors/imu.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "sim/world/uav.hpp"  // kGravity

namespace sylva::sim {
namespace {

// An ideal IMU: no noise, bias, imperfection or vibration.
ImuConfig Ideal() {
  ImuConfig c;
  c.accel = {0, 0, 0, 0, 0, 16 * 9.80665};
  c.gyro = {0, 0, 0, 0, 0, 35};
  c.vibration_hz.clear();
  return c;
}

BodyState At(double t_s) {
  BodyState s;
  s.t_ns = static_cast<msgs::TimeNs>(std::llround(t_s * 1e9));
  return s;
}

TEST(Imu, AnIdealImuReadsGravityAndRotation) {
  ImuSimulator imu(Ideal(), 1);
  BodyState s = At(0);
  msgs::ImuSample m = imu.Sample(s, nullptr, nullptr);
  EXPECT_NEAR((m.accel_mps2 - Eigen::Vector3d(0, 0, kGravity)).norm(), 0, 1e-12);  // level, at rest
  s.q_world_body = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  s.omega_body = {0.1, -0.2, 0.3};
  s.a_world = {1, 0, 0};
  m = imu.Sample(s, nullptr, nullptr);
  // Rolled 90 deg about x: world up is body -y... R^T (a + g) = (1, g, 0).
  EXPECT_NEAR((m.accel_mps2 - Eigen::Vector3d(1, kGravity, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((m.gyro_radps - s.omega_body).norm(), 0, 1e-15);
}

TEST(Imu, SamplesAtItsRateFromTheTrajectory) {
  Trajectory t;
  for (int i = 0; i <= 1000; ++i) t.push_back(At(i * 1e-3));
  const ImuRecord r = SimulateImu(t, ImuConfig{}, 3);
  ASSERT_EQ(r.samples.size(), 401u);  // 1 s at 400 Hz, both ends
  EXPECT_EQ(r.samples[1].stamp_ns - r.samples[0].stamp_ns, 2'500'000);
  EXPECT_EQ(r.samples.size(), r.truth.size());
  const ImuRecord again = SimulateImu(t, ImuConfig{}, 3);
  EXPECT_EQ(again.samples.back().accel_mps2, r.samples.back().accel_mps2);  // reproducible
  EXPECT_NE(SimulateImu(t, ImuConfig{}, 4).samples.back().accel_mps2, r.samples.back().accel_mps2);
}

TEST(Imu, SaturatesAtItsRange) {
  ImuSimulator imu(Ideal(), 1);
  BodyState s = At(0);
  s.a_world = {300, 0, 0};
  bool clipped = false;
  const msgs::ImuSample m = imu.Sample(s, nullptr, &clipped);
  EXPECT_TRUE(clipped);
  EXPECT_DOUBLE_EQ(m.accel_mps2.x(), 16 * 9.80665);
}

TEST(Imu, TurnOnBiasesHaveTheirSigma) {
  ImuConfig c = Ideal();
  c.accel.turn_on_sigma = 0.05;
  double sum2 = 0;
  int n = 0;
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    ImuTruth tr;
    ImuSimulator(c, seed).Sample(At(0), &tr, nullptr);
    sum2 += tr.accel_bias.squaredNorm();
    n += 3;
  }
  // 1200 draws: the sample sd is within 4 / sqrt(2 * 1200) = 8 % of sigma.
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.05, 0.08 * 0.05);
}

TEST(Imu, VibrationAddsItsPower) {
  ImuConfig c = Ideal();
  c.vibration_hz = {75, 150};
  c.vibration_accel_mps2 = 0.3;
  ImuSimulator imu(c, 5);
  double power = 0;
  const int n = 40000;
  for (int k = 0; k < n; ++k) {
    const msgs::ImuSample m = imu.Sample(At(k / 400.0), nullptr, nullptr);
    power += (m.accel_mps2 - Eigen::Vector3d(0, 0, kGravity)).squaredNorm();
  }
  // Two tones of amplitude 0.3 along unit directions: mean square 2 * 0.3^2 / 2.
  EXPECT_NEAR(power / n, 0.09, 0.09 * 0.02);
}

// Overlapping Allan variance of a rate signal sampled at dt, at cluster size m.
double AllanVariance(const std::vector<double>& theta, double dt, long m) {
  const long n = static_cast<long>(theta.size()) - 1;
  double sum = 0;
  for (long k = 0; k + 2 * m <= n; ++k) {
    const double d = theta[k + 2 * m] - 2 * theta[k + m] + theta[k];
    sum += d * d;
  }
  const double tau = m * dt;
  return sum / (2 * tau * tau * (n - 2 * m + 1));
}

// Fits sigma^2(tau) = N^2 / tau + K^2 tau / 3 (white noise + bias random walk) by least squares
// on relative residuals over log-spaced tau; returns (N, K).
std::pair<double, double> FitAllan(const std::vector<double>& theta, double dt) {
  std::vector<double> taus, vars;
  const long n = static_cast<long>(theta.size()) - 1;
  for (double m = 2; m < n / 12.0; m *= 1.6) {
    taus.push_back(std::floor(m) * dt);
    vars.push_back(AllanVariance(theta, dt, static_cast<long>(m)));
  }
  Eigen::MatrixXd A(taus.size(), 2);
  Eigen::VectorXd b = Eigen::VectorXd::Ones(taus.size());
  for (std::size_t i = 0; i < taus.size(); ++i) {
    A(i, 0) = 1.0 / taus[i] / vars[i];
    A(i, 1) = taus[i] / 3.0 / vars[i];
  }
  const Eigen::Vector2d x = A.colPivHouseholderQr().solve(b);
  return {std::sqrt(x[0]), std::sqrt(x[1])};
}

TEST(Imu, AllanDeviationOfAStaticRecordRecoversTheNoiseModel) {
  ImuConfig c;  // VN-200 densities and random walks, everything else off
  c.rate_hz = 200;
  c.accel.turn_on_sigma = c.gyro.turn_on_sigma = 0;
  c.accel.scale_sigma_ppm = c.gyro.scale_sigma_ppm = 0;
  c.accel.misalignment_sigma_rad = c.gyro.misalignment_sigma_rad = 0;
  c.vibration_hz.clear();
  ImuSimulator imu(c, 2024);
  const double dt = 1.0 / c.rate_hz;
  const long samples = static_cast<long>(6 * 3600 * c.rate_hz);  // six hours at rest
  // All three axes of each triad; the fitted variances are averaged over the axes (a 6 h record
  // of one axis leaves ~15 % scatter on the random walk across seeds, three axes ~8 %).
  std::vector<std::vector<double>> theta(6, std::vector<double>(samples + 1, 0.0));
  for (long k = 0; k < samples; ++k) {
    const msgs::ImuSample m = imu.Sample(At(k * dt), nullptr, nullptr);
    const Eigen::Vector3d a = m.accel_mps2 - Eigen::Vector3d(0, 0, kGravity);
    for (int i = 0; i < 3; ++i) {
      theta[i][k + 1] = theta[i][k] + a[i] * dt;
      theta[3 + i][k + 1] = theta[3 + i][k] + m.gyro_radps[i] * dt;
    }
  }
  double na2 = 0, ka2 = 0, ng2 = 0, kg2 = 0;
  for (int i = 0; i < 3; ++i) {
    const auto [n1, k1] = FitAllan(theta[i], dt);
    const auto [n2, k2] = FitAllan(theta[3 + i], dt);
    na2 += n1 * n1 / 3, ka2 += k1 * k1 / 3, ng2 += n2 * n2 / 3, kg2 += k2 * k2 / 3;
  }
  const double na = std::sqrt(na2), ka = std::sqrt(ka2), ng = std::sqrt(ng2), kg = std::sqrt(kg2);
  EXPECT_NEAR(na, c.accel.noise_density, 0.10 * c.accel.noise_density);
  EXPECT_NEAR(ka, c.accel.random_walk, 0.10 * c.accel.random_walk);
  EXPECT_NEAR(ng, c.gyro.noise_density, 0.10 * c.gyro.noise_density);
  EXPECT_NEAR(kg, c.gyro.random_walk, 0.10 * c.gyro.random_walk);
}

TEST(Imu, ValidationNamesTheField) {
  ImuConfig c;
  c.rate_hz = 5000;
  EXPECT_EQ(c.Validate().rfind("rate_hz:", 0), 0u);
  c = ImuConfig{};
  c.gyro.noise_density = -1;
  EXPECT_EQ(c.Validate().rfind("gyro.noise_density:", 0), 0u);
  c = ImuConfig{};
  c.vibration_hz = {300};  // above Nyquist at 400 Hz
  EXPECT_EQ(c.Validate().rfind("vibration_hz:", 0), 0u);
}

}  // namespace
}  // namespace sylva::sim
