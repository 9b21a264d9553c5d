#include "system/graph/factors.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace sylva::graph {
namespace {

lio::NavState State(const double* q, const double* p, const double* v) {
  lio::NavState s;
  s.R = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
  s.p = Eigen::Map<const Eigen::Vector3d>(p);
  s.v = Eigen::Map<const Eigen::Vector3d>(v);
  return s;
}

}  // namespace

ImuFactor::ImuFactor(const lio::ImuPreintegration& pre, double min_sigma_rad, double min_sigma_v,
                     double min_sigma_p)
    : pre_(pre) {
  // Square-root information D^-1/2 V^T from Sigma = V D V^T. A floor on the eigenvalues (and on
  // the diagonal before) keeps short intervals, whose position variance shrinks as dt^3, from
  // weights that make the normal equations numerically singular.
  Eigen::Matrix<double, 9, 9> cov = 0.5 * (pre.covariance() + pre.covariance().transpose());
  for (int k = 0; k < 3; ++k) {
    cov(k, k) += min_sigma_rad * min_sigma_rad;
    cov(3 + k, 3 + k) += min_sigma_v * min_sigma_v;
    cov(6 + k, 6 + k) += min_sigma_p * min_sigma_p;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> es(cov);
  const Eigen::Matrix<double, 9, 1> d = es.eigenvalues().cwiseMax(1e-12);
  sqrt_information_ = d.cwiseSqrt().cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
  sigma_bg_ = std::sqrt(pre.gyro_bias_variance()) + 1e-6;
  sigma_ba_ = std::sqrt(pre.accel_bias_variance()) + 1e-5;
}

bool ImuFactor::operator()(const double* qi, const double* pi, const double* vi, const double* bgi,
                           const double* bai, const double* qj, const double* pj, const double* vj,
                           const double* bgj, const double* baj, double* residual) const {
  const Eigen::Map<const Eigen::Vector3d> bg_i(bgi), ba_i(bai), bg_j(bgj), ba_j(baj);
  const lio::Vector9d r =
      pre_.Residual(State(qi, pi, vi), State(qj, pj, vj), bg_i, ba_i, lio::GravityVector());
  Eigen::Map<Eigen::Matrix<double, 15, 1>> out(residual);
  out.head<9>() = sqrt_information_ * r;
  out.segment<3>(9) = (bg_j - bg_i) / sigma_bg_;
  out.segment<3>(12) = (ba_j - ba_i) / sigma_ba_;
  return out.allFinite();
}

ceres::CostFunction* ImuFactor::Create(const lio::ImuPreintegration& pre, double min_sigma_rad,
                                       double min_sigma_v, double min_sigma_p) {
  return new ceres::NumericDiffCostFunction<ImuFactor, ceres::CENTRAL, 15, 4, 3, 3, 3, 3, 4, 3, 3,
                                            3, 3>(
      new ImuFactor(pre, min_sigma_rad, min_sigma_v, min_sigma_p));
}

BetweenFactor::BetweenFactor(const Eigen::Isometry3d& T_i_j, const Eigen::Matrix<double, 6, 1>& s)
    : BetweenFactor(T_i_j, Eigen::Matrix<double, 6, 6>(s.cwiseInverse().asDiagonal())) {}

BetweenFactor::BetweenFactor(const Eigen::Isometry3d& T_i_j,
                             const Eigen::Matrix<double, 6, 6>& sqrt_information)
    : dq(Eigen::Quaterniond(T_i_j.linear()).normalized()),
      dp(T_i_j.translation()),
      L(sqrt_information) {}

ceres::CostFunction* BetweenFactor::Create(const Eigen::Isometry3d& T_i_j,
                                           const Eigen::Matrix<double, 6, 1>& sigma) {
  return new ceres::AutoDiffCostFunction<BetweenFactor, 6, 4, 3, 4, 3>(
      new BetweenFactor(T_i_j, sigma));
}

ceres::CostFunction* BetweenFactor::Create(const Eigen::Isometry3d& T_i_j,
                                           const Eigen::Matrix<double, 6, 6>& sqrt_information) {
  return new ceres::AutoDiffCostFunction<BetweenFactor, 6, 4, 3, 4, 3>(
      new BetweenFactor(T_i_j, sqrt_information));
}

Eigen::Matrix<double, 6, 6> RegistrationSqrtInformation(const Eigen::Matrix<double, 6, 6>& H,
                                                        double residual_sigma_m,
                                                        const Eigen::Matrix3d& R_j,
                                                        const Eigen::Matrix<double, 6, 1>& sigma) {
  using Matrix6d = Eigen::Matrix<double, 6, 6>;
  // The step's residual is (R_j^T dphi, R_j^T dt) to first order for a world-frame error
  // (dphi, dt) of keyframe j (the sensor's lever arm to the body origin neglected).
  Matrix6d A = Matrix6d::Zero();
  A.topLeftCorner<3, 3>() = R_j.transpose();
  A.bottomRightCorner<3, 3>() = R_j.transpose();
  const Matrix6d info =
      A * (0.5 * (H + H.transpose())) * A.transpose() / (residual_sigma_m * residual_sigma_m);
  const Eigen::SelfAdjointEigenSolver<Matrix6d> es(info);
  // Covariance: the registration's (eigenvalues floored: a direction it did not see at all has
  // a variance of 1e6) plus the floor's; information is its inverse.
  const Eigen::Matrix<double, 6, 1> variance = es.eigenvalues().cwiseMax(1e-6).cwiseInverse();
  const Matrix6d cov = es.eigenvectors() * variance.asDiagonal() * es.eigenvectors().transpose() +
                       Matrix6d(sigma.cwiseAbs2().asDiagonal());
  const Eigen::SelfAdjointEigenSolver<Matrix6d> ec(cov);
  return ec.eigenvalues().cwiseMax(1e-18).cwiseInverse().cwiseSqrt().asDiagonal() *
         ec.eigenvectors().transpose();
}

ceres::CostFunction* PriorFactor::Create(const PriorFactor& f) {
  return new ceres::AutoDiffCostFunction<PriorFactor, 15, 4, 3, 3, 3, 3>(new PriorFactor(f));
}

ceres::CostFunction* GpsFactor::Create(const Eigen::Vector3d& enu, const Eigen::Vector3d& sigma,
                                       const Eigen::Vector3d& antenna_in_body) {
  return new ceres::AutoDiffCostFunction<GpsFactor, 3, 4, 3, 4>(
      new GpsFactor(enu, sigma, antenna_in_body));
}

}  // namespace sylva::graph
