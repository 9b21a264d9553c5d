#include "system/lio/so3.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "numeric_jacobian.hpp"

namespace sylva::lio {
namespace {

TEST(So3, ExpAndLogAreInverse) {
  for (const Eigen::Vector3d& phi : {Eigen::Vector3d(0.3, -0.2, 0.1),
                                     Eigen::Vector3d(1e-9, 0, 2e-9), Eigen::Vector3d(0, 3.0, 0)}) {
    EXPECT_LT((Log(Exp(phi)) - phi).norm(), 1e-9) << phi.transpose();
    EXPECT_LT((Exp(phi).transpose() * Exp(phi) - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  }
  EXPECT_LT((Skew(Eigen::Vector3d(1, 2, 3)) * Eigen::Vector3d(4, 5, 6) -
             Eigen::Vector3d(1, 2, 3).cross(Eigen::Vector3d(4, 5, 6)))
                .norm(),
            1e-12);
}

TEST(So3, RightJacobianMatchesFiniteDifferences) {
  // Exp(phi + d) = Exp(phi) Exp(Jr(phi) d) to first order.
  for (const Eigen::Vector3d& phi :
       {Eigen::Vector3d(0.4, -0.7, 0.2), Eigen::Vector3d(1e-8, 0, 0)}) {
    const auto f = [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
      return Log(Exp(phi).transpose() * Exp(phi + d));
    };
    const Eigen::MatrixXd numeric = testing::NumericJacobian(f, Eigen::Vector3d::Zero());
    EXPECT_LT(testing::RelativeError(numeric, RightJacobian(phi)), 1e-6) << phi.transpose();
    EXPECT_LT((RightJacobianInverse(phi) * RightJacobian(phi) - Eigen::Matrix3d::Identity()).norm(),
              1e-9);
  }
}

}  // namespace
}  // namespace sylva::lio
