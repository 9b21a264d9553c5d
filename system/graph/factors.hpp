#pragma once
// The back end's factors as Ceres cost functions (included by the graph's sources and tests
// only: Ceres stays out of widely included headers). Parameter blocks per keyframe: rotation as
// an Eigen quaternion (x, y, z, w; EigenQuaternionManifold), position, velocity (world), gyro
// bias, accelerometer bias. Every residual is whitened (divided by its standard deviation or
// multiplied by the square-root information).

#include <ceres/ceres.h>

#include <Eigen/Geometry>

#include "system/lio/imu_preintegration.hpp"

namespace sylva::graph {

// IMU preintegration factor between keyframes i and j (T-Eq. 4.17-4.20): the nine increment
// residuals whitened by the preintegration's covariance, then the two bias random walks.
// Blocks: q_i p_i v_i bg_i ba_i q_j p_j v_j bg_j ba_j. Differentiated numerically (central
// differences) through ImuPreintegration::Residual, so the residual has one definition.
class ImuFactor {
 public:
  // Floors added to the increments' standard deviations (rad, m/s, m): what the white-noise
  // model leaves out (scale factor, misalignment, vibration, a gravity slightly off) at keyframe
  // intervals of about a second. Their defaults are ImuFactorConfig's (backend.hpp).
  ImuFactor(const lio::ImuPreintegration& pre, double min_sigma_rad, double min_sigma_v,
            double min_sigma_p);
  bool operator()(const double* qi, const double* pi, const double* vi, const double* bgi,
                  const double* bai, const double* qj, const double* pj, const double* vj,
                  const double* bgj, const double* baj, double* residual) const;
  static ceres::CostFunction* Create(const lio::ImuPreintegration& pre, double min_sigma_rad,
                                     double min_sigma_v, double min_sigma_p);

 private:
  lio::ImuPreintegration pre_;
  Eigen::Matrix<double, 9, 9> sqrt_information_;
  double sigma_bg_, sigma_ba_;
};

// Relative pose between keyframes i and j (T-Eq. 4.28: the LiDAR odometry's T_i^-1 T_j, or a loop
// closure's registration): r = (Log(dR^T R_i^T R_j) / sigma_rad, (R_i^T (p_j - p_i) - dp) /
// sigma_m). Blocks: q_i p_i q_j p_j.
struct BetweenFactor {
  BetweenFactor(const Eigen::Isometry3d& T_i_j, const Eigen::Matrix<double, 6, 1>& sigma);
  // With a full square-root information L (residual L [rotation error; translation error]).
  BetweenFactor(const Eigen::Isometry3d& T_i_j,
                const Eigen::Matrix<double, 6, 6>& sqrt_information);
  template <typename T>
  bool operator()(const T* qi, const T* pi, const T* qj, const T* pj, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> Qi(qi), Qj(qj);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> Pi(pi), Pj(pj);
    const Eigen::Quaternion<T> e = dq.cast<T>().conjugate() * (Qi.conjugate() * Qj);
    // 2 vec(e) is the rotation vector to first order (exact enough for factors near their optimum).
    const T sign = e.w() < T(0) ? T(-1) : T(1);
    const Eigen::Matrix<T, 3, 1> dp_est = Qi.conjugate() * (Pj - Pi);
    Eigen::Matrix<T, 6, 1> r;
    for (int k = 0; k < 3; ++k) r[k] = T(2) * sign * e.vec()[k], r[3 + k] = dp_est[k] - T(dp[k]);
    Eigen::Map<Eigen::Matrix<T, 6, 1>> out(residual);
    out = L.cast<T>() * r;
    return true;
  }
  static ceres::CostFunction* Create(const Eigen::Isometry3d& T_i_j,
                                     const Eigen::Matrix<double, 6, 1>& sigma);
  static ceres::CostFunction* Create(const Eigen::Isometry3d& T_i_j,
                                     const Eigen::Matrix<double, 6, 6>& sqrt_information);
  Eigen::Quaterniond dq;
  Eigen::Vector3d dp;
  Eigen::Matrix<double, 6, 6> L;  // square-root information on (rotation (rad), translation (m))
};

// The square-root information of a relative-pose step from a scan registration's Gauss-Newton
// Hessian `H` (unit-weight distances, world-frame rotation about the sensor then translation,
// residual sigma `residual_sigma_m`) of keyframe j, whose body-to-world rotation is `R_j`,
// with the step's own floor `sigma` added as covariance: directions the registration
// constrained weakly get little weight, none gets more than the floor allows.
Eigen::Matrix<double, 6, 6> RegistrationSqrtInformation(const Eigen::Matrix<double, 6, 6>& H,
                                                        double residual_sigma_m,
                                                        const Eigen::Matrix3d& R_j,
                                                        const Eigen::Matrix<double, 6, 1>& sigma);

// Absolute pose, velocity and bias prior (the first keyframe anchors the gauge).
// Blocks: q p v bg ba; residual 15.
struct PriorFactor {
  template <typename T>
  bool operator()(const T* q, const T* p, const T* v, const T* bg, const T* ba, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> Q(q);
    const Eigen::Quaternion<T> e = q0.cast<T>().conjugate() * Q;
    const T sign = e.w() < T(0) ? T(-1) : T(1);
    for (int k = 0; k < 3; ++k) {
      residual[k] = T(2) * sign * e.vec()[k] / T(sigma_rad);
      residual[3 + k] = (p[k] - T(p0[k])) / T(sigma_m);
      residual[6 + k] = (v[k] - T(v0[k])) / T(sigma_v);
      residual[9 + k] = (bg[k] - T(bg0[k])) / T(sigma_bg);
      residual[12 + k] = (ba[k] - T(ba0[k])) / T(sigma_ba);
    }
    return true;
  }
  static ceres::CostFunction* Create(const PriorFactor& f);
  Eigen::Quaterniond q0 = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero(), v0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d bg0 = Eigen::Vector3d::Zero(), ba0 = Eigen::Vector3d::Zero();
  double sigma_rad = 1e-3, sigma_m = 1e-3, sigma_v = 0.1, sigma_bg = 1e-2, sigma_ba = 0.1;
};

// A GNSS position (local east-north-up, metres) at a keyframe. The stack's world frame is
// gravity-aligned with an arbitrary yaw and origin, so the factor carries the world -> ENU
// alignment as a 4-vector block (yaw, tx, ty, tz): r = (Rz(yaw) (p + R a) + t - enu) / sigma,
// with `a` the antenna's position in the body frame. Blocks: q p alignment.
struct GpsFactor {
  GpsFactor(const Eigen::Vector3d& enu, const Eigen::Vector3d& sigma,
            const Eigen::Vector3d& antenna_in_body)
      : enu(enu), sigma(sigma), antenna(antenna_in_body) {}
  template <typename T>
  bool operator()(const T* q, const T* p, const T* align, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> Q(q);
    const Eigen::Matrix<T, 3, 1> a = Q * antenna.cast<T>();
    const T c = cos(align[0]), s = sin(align[0]);
    const T x = p[0] + a[0], y = p[1] + a[1], z = p[2] + a[2];
    residual[0] = (c * x - s * y + align[1] - T(enu[0])) / T(sigma[0]);
    residual[1] = (s * x + c * y + align[2] - T(enu[1])) / T(sigma[1]);
    residual[2] = (z + align[3] - T(enu[2])) / T(sigma[2]);
    return true;
  }
  static ceres::CostFunction* Create(const Eigen::Vector3d& enu, const Eigen::Vector3d& sigma,
                                     const Eigen::Vector3d& antenna_in_body);
  Eigen::Vector3d enu, sigma, antenna;
};

}  // namespace sylva::graph
