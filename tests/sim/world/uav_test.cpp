#include "sim/world/uav.hpp"

#include <gtest/gtest.h>

#include "sim/world/mujoco_support.hpp"

namespace sylva::sim {
namespace {

TEST(Uav, DefaultsAreValidAndBadValuesNameTheirField) {
  EXPECT_EQ(UavConfig{}.Validate(), "");
  UavConfig u;
  u.max_thrust_to_weight = 0.9;
  EXPECT_EQ(u.Validate().rfind("max_thrust_to_weight:", 0), 0u);
  u = UavConfig{};
  u.inertia_kgm2.y() = 0;
  EXPECT_EQ(u.Validate().rfind("inertia_kgm2:", 0), 0u);
}

TEST(Uav, PhysicsModelHasTheConfiguredMassAndInertia) {
  UavConfig u;
  u.mass_kg = 7.5;
  u.inertia_kgm2 = {0.3, 0.4, 0.6};
  const MjModelPtr m = LoadMjcfString(UavPhysicsMjcf(u, 0.001), "uav");
  EXPECT_DOUBLE_EQ(m->body_mass[1], 7.5);
  EXPECT_NEAR(m->body_inertia[3 * 1 + 1], 0.4, 1e-12);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.001);
  EXPECT_EQ(m->nq, 7);  // one free joint
}

TEST(Uav, PayloadIsPitchedDownByTheMountAngle) {
  const Eigen::Isometry3d T = PayloadMount(30);
  const Eigen::Vector3d forward = T.linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(forward.z(), -std::sin(30 * M_PI / 180), 1e-12);  // nose down
  EXPECT_NEAR(forward.x(), std::cos(30 * M_PI / 180), 1e-12);
  const MjModelPtr m = LoadMjcfString(
      "<mujoco><worldbody>" + UavVisualMjcf(UavConfig{}, 30) + "</worldbody></mujoco>", "visual");
  const int payload = mj_name2id(m.get(), mjOBJ_BODY, "payload");
  ASSERT_GE(payload, 0);
  const Eigen::Quaterniond q(m->body_quat[4 * payload], m->body_quat[4 * payload + 1],
                             m->body_quat[4 * payload + 2], m->body_quat[4 * payload + 3]);
  EXPECT_NEAR(q.angularDistance(Eigen::Quaterniond(T.linear())), 0.0, 1e-9);
}

}  // namespace
}  // namespace sylva::sim
