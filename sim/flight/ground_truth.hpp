#pragma once
// Ground truth of a rigid frame moving with the UAV, sampled at the physics rate (1 kHz): the
// airframe (the MuJoCo body the controller flies) or the body frame of docs/sensors.md, which is
// the IMU's, at the payload's centre of mass, pitched with the payload. Truth only: never handed to
// system/.

#include <Eigen/Geometry>
#include <vector>

#include "system/msgs/time.hpp"

namespace sylva::sim {

struct BodyState {
  msgs::TimeNs t_ns = 0;                                   // true time since flight start
  Eigen::Vector3d p_world_body = Eigen::Vector3d::Zero();  // position (m)
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();  // velocity (m/s)
  Eigen::Vector3d a_world = Eigen::Vector3d::Zero();  // acceleration, gravity not included (m/s^2)
  Eigen::Vector3d omega_body = Eigen::Vector3d::Zero();  // angular rate in the body frame (rad/s)
  Eigen::Vector3d alpha_body =
      Eigen::Vector3d::Zero();  // angular acceleration, body frame (rad/s^2)
};

using Trajectory = std::vector<BodyState>;

// The state at any time between two samples of a uniformly sampled trajectory: positions,
// velocities and rates interpolated linearly, orientation by slerp; clamped at the ends.
BodyState Interpolate(const Trajectory& truth, msgs::TimeNs t_ns);

// The trajectory of a frame rigidly attached to a moving one at T_frame_attached (rigid-body
// kinematics: v + w x r, a + alpha x r + w x (w x r); rates rotated into the attached frame).
BodyState Attach(const BodyState& frame, const Eigen::Isometry3d& T_frame_attached);
Trajectory Attach(const Trajectory& frame, const Eigen::Isometry3d& T_frame_attached);

}  // namespace sylva::sim
