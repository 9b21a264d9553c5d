#pragma once
// Multirotor flight controller: a position/velocity loop with acceleration feed-forward gives the
// thrust vector (tilt and thrust limited), a geometric attitude controller on SO(3) (Lee, Leok,
// McClamroch 2010) gives the body torque. Rotor dynamics are the plant's business (sim/flight).

#include <Eigen/Geometry>

#include "sim/flight/reference_trajectory.hpp"
#include "sim/world/uav.hpp"

namespace sylva::sim {

struct ControllerGains {
  double kp_pos = 2.25;  // 1/s^2   (natural frequency 1.5 rad/s)
  double kd_pos = 2.7;   // 1/s     (damping 0.9)
  double ki_pos = 0.2;   // 1/s^3   integral on position error (wind, model mismatch)
  double k_att = 36;     // 1/s^2   attitude loop, per unit inertia
  double k_rate = 10;    // 1/s
  std::string Validate() const;
};

struct ControlState {
  Eigen::Vector3d p, v;  // world
  Eigen::Quaterniond q;  // world <- body
  Eigen::Vector3d omega_body;
};

struct ControlOutput {
  double thrust_n = 0;  // along body +z
  Eigen::Vector3d torque_body = Eigen::Vector3d::Zero();
  bool tilt_limited = false, thrust_limited = false;
};

class Controller {
 public:
  Controller(const UavConfig& uav, const ControllerGains& gains) : uav_(uav), gains_(gains) {}
  ControlOutput Compute(const ControlState& state, const ReferenceSample& ref, double dt);

 private:
  UavConfig uav_;
  ControllerGains gains_;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
};

// Aerodynamic drag force on the airframe (world frame, N).
Eigen::Vector3d DragForce(const UavConfig& uav, const Eigen::Vector3d& v_world);

}  // namespace sylva::sim
