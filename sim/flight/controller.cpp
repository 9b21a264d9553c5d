#include "sim/flight/controller.hpp"

#include <algorithm>
#include <cmath>

namespace sylva::sim {
namespace {

Eigen::Vector3d Vee(const Eigen::Matrix3d& m) { return {m(2, 1), m(0, 2), m(1, 0)}; }

}  // namespace

std::string ControllerGains::Validate() const {
  // Upper bounds keep each loop well inside what a 1 kHz step can integrate.
  if (!(kp_pos > 0 && kp_pos <= 100)) return "kp_pos: must be in (0, 100] (1/s^2)";
  if (!(kd_pos > 0 && kd_pos <= 100)) return "kd_pos: must be in (0, 100] (1/s)";
  if (!(ki_pos >= 0 && ki_pos <= 100)) return "ki_pos: must be in [0, 100] (1/s^3)";
  if (!(k_att > 0 && k_att <= 10000)) return "k_att: must be in (0, 10000] (1/s^2)";
  if (!(k_rate > 0 && k_rate <= 500)) return "k_rate: must be in (0, 500] (1/s)";
  return {};
}

Eigen::Vector3d DragForce(const UavConfig& u, const Eigen::Vector3d& v) {
  return -(u.drag_linear + u.drag_quadratic * v.norm()) * v;
}

ControlOutput Controller::Compute(const ControlState& s, const ReferenceSample& ref, double dt) {
  ControlOutput out;
  const Eigen::Vector3d e_p = ref.p - s.p, e_v = ref.v - s.v;
  integral_ += e_p * dt;
  integral_ = integral_.cwiseMax(-2.0).cwiseMin(2.0);  // anti wind-up (m s)
  const Eigen::Vector3d a_cmd =
      ref.a + gains_.kp_pos * e_p + gains_.kd_pos * e_v + gains_.ki_pos * integral_;
  // Required force: m (a + g) minus what drag already provides.
  Eigen::Vector3d f =
      uav_.mass_kg * (a_cmd + Eigen::Vector3d(0, 0, kGravity)) - DragForce(uav_, s.v);
  f.z() = std::max(f.z(), 0.2 * uav_.mass_kg * kGravity);
  // Tilt limit: keep the vertical component, shrink the horizontal one.
  const double max_tilt = uav_.max_tilt_deg * M_PI / 180.0;
  const double horiz = f.head<2>().norm(), horiz_max = f.z() * std::tan(max_tilt);
  if (horiz > horiz_max) {
    f.head<2>() *= horiz_max / horiz;
    out.tilt_limited = true;
  }
  const double max_thrust = uav_.max_thrust_to_weight * uav_.mass_kg * kGravity;
  const Eigen::Matrix3d R = s.q.toRotationMatrix();
  // Thrust is the projection of f on the current body z (standard for geometric control).
  out.thrust_n = f.dot(R.col(2));
  if (out.thrust_n > max_thrust) out.thrust_n = max_thrust, out.thrust_limited = true;
  out.thrust_n = std::max(out.thrust_n, 0.0);

  // Desired attitude: body z along f, heading from the reference yaw.
  const Eigen::Vector3d zb = f.normalized();
  const Eigen::Vector3d xc(std::cos(ref.yaw), std::sin(ref.yaw), 0);
  const Eigen::Vector3d yb = zb.cross(xc).normalized();
  Eigen::Matrix3d Rd;
  Rd.col(0) = yb.cross(zb);
  Rd.col(1) = yb;
  Rd.col(2) = zb;
  const Eigen::Vector3d e_R = 0.5 * Vee(Rd.transpose() * R - R.transpose() * Rd);
  const Eigen::Vector3d omega_d = R.transpose() * Rd * Eigen::Vector3d(0, 0, ref.yaw_rate);
  const Eigen::Vector3d e_w = s.omega_body - omega_d;
  const Eigen::Vector3d J = uav_.inertia_kgm2;
  out.torque_body = J.cwiseProduct(-gains_.k_att * e_R - gains_.k_rate * e_w) +
                    s.omega_body.cross(J.cwiseProduct(s.omega_body));
  out.torque_body = out.torque_body.cwiseMax(-uav_.max_torque_nm).cwiseMin(uav_.max_torque_nm);
  return out;
}

}  // namespace sylva::sim
