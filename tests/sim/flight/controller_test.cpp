#include "sim/flight/controller.hpp"

#include <gtest/gtest.h>

namespace sylva::sim {
namespace {

ControlState AtRest(const Eigen::Vector3d& p) {
  return {p, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()};
}

TEST(Controller, HoversWithThrustEqualToWeight) {
  const UavConfig uav;
  Controller c(uav, ControllerGains{});
  ReferenceSample ref;
  ref.p = {1, 2, 3};
  const ControlOutput u = c.Compute(AtRest({1, 2, 3}), ref, 0.001);
  EXPECT_NEAR(u.thrust_n, uav.mass_kg * kGravity, 1e-9);
  EXPECT_LT(u.torque_body.norm(), 1e-9);
  EXPECT_FALSE(u.tilt_limited);
}

TEST(Controller, PushesTowardsThePositionError) {
  Controller c(UavConfig{}, ControllerGains{});
  ReferenceSample ref;
  ref.p = {1, 0, 0};  // 1 m ahead along x: pitch nose-down, i.e. positive torque about body y
  const ControlOutput u = c.Compute(AtRest({0, 0, 0}), ref, 0.001);
  EXPECT_GT(u.torque_body.y(), 0.0);
  EXPECT_NEAR(u.torque_body.x(), 0.0, 1e-9);
}

TEST(Controller, LimitsTiltAndThrust) {
  const UavConfig uav;
  Controller c(uav, ControllerGains{});
  ReferenceSample ref;
  ref.p = {100, 0, 100};  // absurd error
  const ControlOutput u = c.Compute(AtRest({0, 0, 0}), ref, 0.001);
  EXPECT_TRUE(u.tilt_limited);
  EXPECT_TRUE(u.thrust_limited);
  EXPECT_LE(u.thrust_n, uav.max_thrust_to_weight * uav.mass_kg * kGravity + 1e-9);
  EXPECT_LE(u.torque_body.cwiseAbs().maxCoeff(), uav.max_torque_nm + 1e-9);
}

TEST(Controller, DragOpposesVelocity) {
  const UavConfig uav;
  const Eigen::Vector3d f = DragForce(uav, {2, 0, 0});
  EXPECT_NEAR(f.x(), -(uav.drag_linear * 2 + uav.drag_quadratic * 4), 1e-12);
  EXPECT_EQ(f.y(), 0.0);
}

}  // namespace
}  // namespace sylva::sim
