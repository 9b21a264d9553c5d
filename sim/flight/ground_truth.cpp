#include "sim/flight/ground_truth.hpp"

#include <algorithm>
#include <cmath>

namespace sylva::sim {

BodyState Interpolate(const Trajectory& truth, msgs::TimeNs t_ns) {
  if (truth.empty()) return {};
  if (t_ns <= truth.front().t_ns) return truth.front();
  if (t_ns >= truth.back().t_ns) return truth.back();
  const msgs::TimeNs dt = truth.size() > 1 ? truth[1].t_ns - truth[0].t_ns : 1;
  const std::size_t i =
      std::min(static_cast<std::size_t>((t_ns - truth.front().t_ns) / dt), truth.size() - 2);
  const BodyState& a = truth[i];
  const BodyState& b = truth[i + 1];
  const double w = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  BodyState s;
  s.t_ns = t_ns;
  s.p_world_body = a.p_world_body + w * (b.p_world_body - a.p_world_body);
  s.q_world_body = a.q_world_body.slerp(w, b.q_world_body);
  s.v_world = a.v_world + w * (b.v_world - a.v_world);
  s.a_world = a.a_world + w * (b.a_world - a.a_world);
  s.omega_body = a.omega_body + w * (b.omega_body - a.omega_body);
  s.alpha_body = a.alpha_body + w * (b.alpha_body - a.alpha_body);
  return s;
}

BodyState Attach(const BodyState& f, const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = f.q_world_body.toRotationMatrix();
  const Eigen::Vector3d r = T.translation();
  const Eigen::Matrix3d Rm = T.linear();
  BodyState s;
  s.t_ns = f.t_ns;
  s.p_world_body = f.p_world_body + R * r;
  s.q_world_body = (f.q_world_body * Eigen::Quaterniond(Rm)).normalized();
  s.v_world = f.v_world + R * f.omega_body.cross(r);
  s.a_world = f.a_world + R * (f.alpha_body.cross(r) + f.omega_body.cross(f.omega_body.cross(r)));
  s.omega_body = Rm.transpose() * f.omega_body;
  s.alpha_body = Rm.transpose() * f.alpha_body;
  return s;
}

Trajectory Attach(const Trajectory& frame, const Eigen::Isometry3d& T) {
  Trajectory out;
  out.reserve(frame.size());
  for (const BodyState& s : frame) out.push_back(Attach(s, T));
  return out;
}

}  // namespace sylva::sim
