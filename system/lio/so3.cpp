#include "system/lio/so3.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace sylva::lio {

Eigen::Matrix3d Skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return S;
}

Eigen::Matrix3d Exp(const Eigen::Vector3d& phi) {
  const double a = phi.norm();
  if (a < 1e-10) return Eigen::Matrix3d::Identity() + Skew(phi);
  return Eigen::AngleAxisd(a, phi / a).toRotationMatrix();
}

Eigen::Vector3d Log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  Eigen::Vector3d v = aa.angle() * aa.axis();
  if (!v.allFinite()) v.setZero();
  return v;
}

Eigen::Matrix3d RightJacobian(const Eigen::Vector3d& phi) {
  const double a = phi.norm();
  const Eigen::Matrix3d S = Skew(phi);
  if (a < 1e-6) return Eigen::Matrix3d::Identity() - 0.5 * S + S * S / 6.0;
  return Eigen::Matrix3d::Identity() - (1 - std::cos(a)) / (a * a) * S +
         (a - std::sin(a)) / (a * a * a) * S * S;
}

Eigen::Matrix3d RightJacobianInverse(const Eigen::Vector3d& phi) {
  const double a = phi.norm();
  const Eigen::Matrix3d S = Skew(phi);
  if (a < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * S + S * S / 12.0;
  return Eigen::Matrix3d::Identity() + 0.5 * S +
         (1 / (a * a) - (1 + std::cos(a)) / (2 * a * std::sin(a))) * S * S;
}

}  // namespace sylva::lio
