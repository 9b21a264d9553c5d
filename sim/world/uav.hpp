#pragma once
// The UAV airframe: a rigid multirotor (default: a loaded DJI M600 Pro, the thesis's platform)
// and the MJCF of its physics model. The physics model holds the UAV alone: the forest is not in
// it, so a physics step costs the same in any forest (obstacles are checked against Embree).

#include <Eigen/Geometry>
#include <string>

namespace sylva::sim {

// Standard gravity (m/s^2): the world's, MuJoCo's and the IMU model's, and the value the payload's
// consumers assume (system/lio).
constexpr double kGravity = 9.80665;

struct UavConfig {
  double mass_kg = 12.5;  // M600 Pro 9.5 kg + ~3 kg payload (thesis, table 3.1)
  Eigen::Vector3d inertia_kgm2{0.9, 0.9, 1.6};  // principal moments about the body axes
  double max_thrust_to_weight = 1.6;            // M600 Pro: 15.5 kg max take-off weight / 9.5 kg
  double max_tilt_deg = 25;                     // attitude limit of the flight controller
  double max_speed_mps = 15;
  double drag_linear = 0.4;              // N per m/s
  double drag_quadratic = 0.35;          // N per (m/s)^2 (0.5 rho Cd A)
  double thrust_time_constant_s = 0.04;  // rotor spin-up lag (first order)
  double max_torque_nm = 12;             // per axis
  double radius_m = 0.9;         // collision sphere: rotor tips to centre (M600: 1.1 m span)
  std::string Validate() const;  // empty when valid
};

// A physics-only MuJoCo model: one free body "uav" with the configured mass and inertia,
// gravity on, contacts off, timestep `dt_s`.
std::string UavPhysicsMjcf(const UavConfig& uav, double dt_s);

// Visual-only UAV for the render model (geom group 3): a mocap body "uav" with a payload
// child "payload" pitched down by `payload_pitch_deg` about the body y axis.
std::string UavVisualMjcf(const UavConfig& uav, double payload_pitch_deg);

// T_body_payload: the payload frame pitched down (nose down) by `pitch_deg` about body y.
Eigen::Isometry3d PayloadMount(double pitch_deg);

}  // namespace sylva::sim
