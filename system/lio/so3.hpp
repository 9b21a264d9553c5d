#pragma once
// SO(3) helpers for the estimator: exponential and logarithm maps, the skew matrix, and the
// right Jacobian and its inverse (Forster et al., "On-Manifold Preintegration", 2017, eq. 8-9).

#include <Eigen/Core>

namespace sylva::lio {

Eigen::Matrix3d Skew(const Eigen::Vector3d& w);
Eigen::Matrix3d Exp(const Eigen::Vector3d& phi);  // rotation vector -> rotation matrix
Eigen::Vector3d Log(const Eigen::Matrix3d& R);    // rotation matrix -> rotation vector (|.| <= pi)
Eigen::Matrix3d RightJacobian(const Eigen::Vector3d& phi);
Eigen::Matrix3d RightJacobianInverse(const Eigen::Vector3d& phi);

}  // namespace sylva::lio
