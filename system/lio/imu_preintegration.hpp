#pragma once
// On-manifold IMU preintegration between two keyframes (thesis T-Eq. 4.14-4.20, after Forster et
// al. 2017): the rotation, velocity and position increments in the first keyframe's body frame,
// their first-order Jacobians with respect to the gyro and accelerometer biases (so a new bias
// estimate corrects them without integrating again), the increments' covariance from the IMU's
// white noise, and the residuals a factor graph minimises. Euler integration, as the thesis's.
// Frames: world z up, gravity (0, 0, -g); the IMU measures specific force and angular rate in
// the body frame.

#include <Eigen/Core>
#include <deque>

#include "system/msgs/messages.hpp"

namespace sylva::lio {

struct ImuNoise {
  // Continuous-time densities (Kalibr's convention; the VN-200's defaults).
  double gyro_noise_density = 1.22e-3 / 20.0;   // rad/s/sqrt(Hz)
  double accel_noise_density = 2.74e-2 / 20.0;  // m/s^2/sqrt(Hz)
  double gyro_random_walk = 2.0e-5;             // rad/s^2/sqrt(Hz)
  double accel_random_walk = 4.0e-4;            // m/s^3/sqrt(Hz)
};

struct NavState {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // R_world_body
  Eigen::Vector3d p = Eigen::Vector3d::Zero();      // world
  Eigen::Vector3d v = Eigen::Vector3d::Zero();      // world
};

using Vector9d = Eigen::Matrix<double, 9, 1>;
using Matrix9d = Eigen::Matrix<double, 9, 9>;

class ImuPreintegration {
 public:
  // Integrates with these biases (the linearisation point of the bias Jacobians).
  ImuPreintegration(const Eigen::Vector3d& bias_gyro, const Eigen::Vector3d& bias_accel,
                    const ImuNoise& noise = {});

  // One IMU sample held for dt seconds (dt > 0; non-finite samples are refused: returns false).
  bool Integrate(const Eigen::Vector3d& accel, const Eigen::Vector3d& gyro, double dt);

  double dt() const { return dt_; }
  int samples() const { return samples_; }
  const Eigen::Matrix3d& delta_R() const { return dR_; }
  const Eigen::Vector3d& delta_v() const { return dv_; }
  const Eigen::Vector3d& delta_p() const { return dp_; }
  const Eigen::Vector3d& bias_gyro() const { return bg_; }
  const Eigen::Vector3d& bias_accel() const { return ba_; }
  // Jacobians of the increments with respect to the biases, at the linearisation point.
  const Eigen::Matrix3d& dR_dbg() const { return dR_dbg_; }
  const Eigen::Matrix3d& dv_dbg() const { return dv_dbg_; }
  const Eigen::Matrix3d& dv_dba() const { return dv_dba_; }
  const Eigen::Matrix3d& dp_dbg() const { return dp_dbg_; }
  const Eigen::Matrix3d& dp_dba() const { return dp_dba_; }
  // Covariance of the increments' errors, order (rotation, velocity, position).
  const Matrix9d& covariance() const { return cov_; }
  // Covariance of the bias random walk over dt, per bias (T-Eq. 4.20's Sigma): density^2 dt.
  double gyro_bias_variance() const;
  double accel_bias_variance() const;

  // The increments corrected to first order for other biases (T-Eq. 4.17-4.19's bracketed terms).
  Eigen::Matrix3d CorrectedDeltaR(const Eigen::Vector3d& bg) const;
  Eigen::Vector3d CorrectedDeltaV(const Eigen::Vector3d& bg, const Eigen::Vector3d& ba) const;
  Eigen::Vector3d CorrectedDeltaP(const Eigen::Vector3d& bg, const Eigen::Vector3d& ba) const;

  // The state at the second keyframe predicted from the first (with the given biases).
  NavState Predict(const NavState& i, const Eigen::Vector3d& bg, const Eigen::Vector3d& ba,
                   const Eigen::Vector3d& gravity) const;

  // T-Eq. 4.17-4.19: (r_R, r_v, r_p) between states i and j with biases bg, ba.
  Vector9d Residual(const NavState& i, const NavState& j, const Eigen::Vector3d& bg,
                    const Eigen::Vector3d& ba, const Eigen::Vector3d& gravity) const;

 private:
  Eigen::Vector3d bg_, ba_;
  ImuNoise noise_;
  double dt_ = 0;
  int samples_ = 0;
  Eigen::Matrix3d dR_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d dv_ = Eigen::Vector3d::Zero(), dp_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d dR_dbg_ = Eigen::Matrix3d::Zero(), dv_dbg_ = Eigen::Matrix3d::Zero(),
                  dv_dba_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dp_dbg_ = Eigen::Matrix3d::Zero(), dp_dba_ = Eigen::Matrix3d::Zero();
  Matrix9d cov_ = Matrix9d::Zero();
};

// Preintegrates time-ordered samples over [from, to] with the given biases, each sample held
// until the next (the one in force at `from` starts the interval).
ImuPreintegration PreintegrateHeld(const std::deque<msgs::ImuSample>& imu, msgs::TimeNs from,
                                   msgs::TimeNs to, const Eigen::Vector3d& bias_gyro,
                                   const Eigen::Vector3d& bias_accel, const ImuNoise& noise);

constexpr double kGravity = 9.80665;
inline Eigen::Vector3d GravityVector() { return {0, 0, -kGravity}; }

}  // namespace sylva::lio
