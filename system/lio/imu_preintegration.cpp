#include "system/lio/imu_preintegration.hpp"

#include <Eigen/Geometry>
#include <algorithm>

#include "system/lio/so3.hpp"
#include "system/msgs/time.hpp"

namespace sylva::lio {

ImuPreintegration::ImuPreintegration(const Eigen::Vector3d& bias_gyro,
                                     const Eigen::Vector3d& bias_accel, const ImuNoise& noise)
    : bg_(bias_gyro), ba_(bias_accel), noise_(noise) {}

bool ImuPreintegration::Integrate(const Eigen::Vector3d& accel, const Eigen::Vector3d& gyro,
                                  double dt) {
  if (!(dt > 0) || !accel.allFinite() || !gyro.allFinite()) return false;
  const Eigen::Vector3d w = gyro - bg_, a = accel - ba_;
  const Eigen::Matrix3d dR_step = Exp(w * dt), Jr = RightJacobian(w * dt), a_skew = Skew(a);
  const double dt2 = dt * dt;

  // Covariance (rotation, velocity, position), propagated with the old increments.
  Matrix9d A = Matrix9d::Identity();
  A.block<3, 3>(0, 0) = dR_step.transpose();
  A.block<3, 3>(3, 0) = -dR_ * a_skew * dt;
  A.block<3, 3>(6, 0) = -0.5 * dR_ * a_skew * dt2;
  A.block<3, 3>(6, 3) = Eigen::Matrix3d::Identity() * dt;
  Eigen::Matrix<double, 9, 3> Bg = Eigen::Matrix<double, 9, 3>::Zero(),
                              Ba = Eigen::Matrix<double, 9, 3>::Zero();
  Bg.block<3, 3>(0, 0) = Jr * dt;
  Ba.block<3, 3>(3, 0) = dR_ * dt;
  Ba.block<3, 3>(6, 0) = 0.5 * dR_ * dt2;
  // Discrete white noise of a sample: density^2 / dt.
  const double qg = noise_.gyro_noise_density * noise_.gyro_noise_density / dt;
  const double qa = noise_.accel_noise_density * noise_.accel_noise_density / dt;
  cov_ = A * cov_ * A.transpose() + qg * Bg * Bg.transpose() + qa * Ba * Ba.transpose();

  // Bias Jacobians (position first: it uses the old velocity and rotation ones).
  dp_dba_ += dv_dba_ * dt - 0.5 * dR_ * dt2;
  dp_dbg_ += dv_dbg_ * dt - 0.5 * dR_ * a_skew * dR_dbg_ * dt2;
  dv_dba_ -= dR_ * dt;
  dv_dbg_ -= dR_ * a_skew * dR_dbg_ * dt;
  dR_dbg_ = dR_step.transpose() * dR_dbg_ - Jr * dt;

  // Increments (T-Eq. 4.14-4.16).
  dp_ += dv_ * dt + 0.5 * dR_ * a * dt2;
  dv_ += dR_ * a * dt;
  dR_ = dR_ * dR_step;
  // Keep dR a rotation despite rounding.
  dR_ = Eigen::Quaterniond(dR_).normalized().toRotationMatrix();
  dt_ += dt;
  ++samples_;
  return true;
}

double ImuPreintegration::gyro_bias_variance() const {
  return noise_.gyro_random_walk * noise_.gyro_random_walk * dt_;
}
double ImuPreintegration::accel_bias_variance() const {
  return noise_.accel_random_walk * noise_.accel_random_walk * dt_;
}

Eigen::Matrix3d ImuPreintegration::CorrectedDeltaR(const Eigen::Vector3d& bg) const {
  return dR_ * Exp(dR_dbg_ * (bg - bg_));
}

Eigen::Vector3d ImuPreintegration::CorrectedDeltaV(const Eigen::Vector3d& bg,
                                                   const Eigen::Vector3d& ba) const {
  return dv_ + dv_dbg_ * (bg - bg_) + dv_dba_ * (ba - ba_);
}

Eigen::Vector3d ImuPreintegration::CorrectedDeltaP(const Eigen::Vector3d& bg,
                                                   const Eigen::Vector3d& ba) const {
  return dp_ + dp_dbg_ * (bg - bg_) + dp_dba_ * (ba - ba_);
}

NavState ImuPreintegration::Predict(const NavState& i, const Eigen::Vector3d& bg,
                                    const Eigen::Vector3d& ba, const Eigen::Vector3d& g) const {
  NavState j;
  j.R = i.R * CorrectedDeltaR(bg);
  j.v = i.v + g * dt_ + i.R * CorrectedDeltaV(bg, ba);
  j.p = i.p + i.v * dt_ + 0.5 * g * dt_ * dt_ + i.R * CorrectedDeltaP(bg, ba);
  return j;
}

Vector9d ImuPreintegration::Residual(const NavState& i, const NavState& j,
                                     const Eigen::Vector3d& bg, const Eigen::Vector3d& ba,
                                     const Eigen::Vector3d& g) const {
  Vector9d r;
  r.segment<3>(0) = Log(CorrectedDeltaR(bg).transpose() * i.R.transpose() * j.R);
  r.segment<3>(3) = i.R.transpose() * (j.v - i.v - g * dt_) - CorrectedDeltaV(bg, ba);
  r.segment<3>(6) =
      i.R.transpose() * (j.p - i.p - i.v * dt_ - 0.5 * g * dt_ * dt_) - CorrectedDeltaP(bg, ba);
  return r;
}

ImuPreintegration PreintegrateHeld(const std::deque<msgs::ImuSample>& imu, msgs::TimeNs from,
                                   msgs::TimeNs to, const Eigen::Vector3d& bias_gyro,
                                   const Eigen::Vector3d& bias_accel, const ImuNoise& noise) {
  ImuPreintegration pre(bias_gyro, bias_accel, noise);
  for (std::size_t k = 0; k < imu.size(); ++k) {
    const msgs::TimeNs start = std::max(imu[k].stamp_ns, from);
    const msgs::TimeNs end = std::min(k + 1 < imu.size() ? imu[k + 1].stamp_ns : to, to);
    if (end <= start) continue;
    pre.Integrate(imu[k].accel_mps2, imu[k].gyro_radps, msgs::NsToSeconds(end - start));
  }
  return pre;
}

}  // namespace sylva::lio
