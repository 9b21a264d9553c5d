#pragma once
// Central-difference Jacobian of a vector function, the one helper every analytic Jacobian of
// the estimator is checked against: J(:, k) = (f(x + h e_k) - f(x - h e_k)) / 2h. Functions on a
// manifold are written by the caller as functions of a tangent-space perturbation at 0.

#include <Eigen/Core>
#include <functional>

namespace sylva::testing {

inline Eigen::MatrixXd NumericJacobian(
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x,
    double h = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    Eigen::VectorXd a = x, b = x;
    a[k] += h;
    b[k] -= h;
    J.col(k) = (f(a) - f(b)) / (2 * h);
  }
  return J;
}

// Largest absolute difference relative to the larger matrix's largest entry (or 1).
inline double RelativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const double scale = std::max({a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff(), 1.0});
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

}  // namespace sylva::testing
