#pragma once
// Ground truth of the UAV body (= IMU frame), sampled at the physics rate (1 kHz). Truth only:
// never handed to system/.

#include <Eigen/Geometry>
#include <vector>

#include "system/msgs/time.hpp"

namespace sylva::sim {

struct BodyState {
  msgs::TimeNs t_ns = 0;                                  // true time since flight start
  Eigen::Vector3d p_world_body = Eigen::Vector3d::Zero(); // position (m)
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();      // velocity (m/s)
  Eigen::Vector3d a_world = Eigen::Vector3d::Zero();      // acceleration, gravity not included (m/s^2)
  Eigen::Vector3d omega_body = Eigen::Vector3d::Zero();   // angular rate in the body frame (rad/s)
};

using Trajectory = std::vector<BodyState>;

// The state at any time between two samples of a uniformly sampled trajectory: positions,
// velocities and rates interpolated linearly, orientation by slerp; clamped at the ends.
BodyState Interpolate(const Trajectory& truth, msgs::TimeNs t_ns);

}  // namespace sylva::sim
