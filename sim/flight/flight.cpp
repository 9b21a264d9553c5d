#include "sim/flight/flight.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "system/msgs/time.hpp"

namespace sylva::sim {
namespace {

bool Finite(const mjData* d, int nq, int nv) {
  for (int i = 0; i < nq; ++i)
    if (!std::isfinite(d->qpos[i])) return false;
  for (int i = 0; i < nv; ++i)
    if (!std::isfinite(d->qvel[i])) return false;
  return true;
}

// Start in a hover at the reference's first point, facing its first heading.
void StartInHover(const mjModel* m, const ReferenceTrajectory& ref, mjData* d) {
  const ReferenceSample r0 = ref.Sample(0);
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(r0.yaw, Eigen::Vector3d::UnitZ()));
  for (int i = 0; i < 3; ++i) d->qpos[i] = r0.p[i];
  d->qpos[3] = q0.w(), d->qpos[4] = q0.x(), d->qpos[5] = q0.y(), d->qpos[6] = q0.z();
  mj_forward(m, d);
}

ControlState ReadState(const mjData* d) {
  ControlState s;
  s.p = Eigen::Vector3d(d->qpos[0], d->qpos[1], d->qpos[2]);
  s.q = Eigen::Quaterniond(d->qpos[3], d->qpos[4], d->qpos[5], d->qpos[6]).normalized();
  s.v = Eigen::Vector3d(d->qvel[0], d->qvel[1], d->qvel[2]);
  s.omega_body = Eigen::Vector3d(d->qvel[3], d->qvel[4], d->qvel[5]);
  return s;
}

// The rotors' thrust along the body's z, the drag and the body torque, applied to `body` in the
// world frame.
void ApplyWrench(const UavConfig& uav, const ControlState& s, double thrust,
                 const Eigen::Vector3d& torque, int body, mjData* d) {
  const Eigen::Matrix3d R = s.q.toRotationMatrix();
  const Eigen::Vector3d force = R.col(2) * thrust + DragForce(uav, s.v);
  const Eigen::Vector3d torque_world = R * torque;
  for (int i = 0; i < 3; ++i) {
    d->xfrc_applied[6 * body + i] = force[i];
    d->xfrc_applied[6 * body + 3 + i] = torque_world[i];
  }
}

// State `s` at time t with the accelerations of the step just taken (d->qacc).
BodyState Airframe(const ControlState& s, double t, const mjData* d) {
  BodyState b;
  b.t_ns = msgs::SecondsToNs(t);
  b.p_world_body = s.p;
  b.q_world_body = s.q;
  b.v_world = s.v;
  b.a_world = Eigen::Vector3d(d->qacc[0], d->qacc[1], d->qacc[2]);
  b.omega_body = s.omega_body;
  b.alpha_body = Eigen::Vector3d(d->qacc[3], d->qacc[4], d->qacc[5]);  // free joint: local frame
  return b;
}

// Counts a surface within the UAV's radius of p; the first is described.
void MonitorProximity(const World& world, const UavConfig& uav, const Eigen::Vector3d& p, double t,
                      FlightStats* st) {
  const NearestSurface n = world.rays().Nearest(p, uav.radius_m);
  if (n.found) {
    if (st->proximity_violations++ == 0) {
      st->first_violation =
          fmt::format("t = {:.2f} s at ({:.1f}, {:.1f}, {:.1f}) m: {:.2f} m from object {}", t,
                      p.x(), p.y(), p.z(), n.distance, n.object_id);
    }
  }
}

// Whether the flight diverged at step time t (a non-finite physics state, off the reference by
// more than allowed, or below the terrain); records why.
bool Diverged(const World& world, const FlightConfig& config, const mjModel* m, const mjData* d,
              const Eigen::Vector3d& p, double err, double t, FlightStats* st) {
  if (!Finite(d, m->nq, m->nv)) {
    ++st->non_finite_states;
    st->diverged = true;
    st->divergence = fmt::format("t = {:.3f} s: the physics produced a non-finite state", t);
    return true;
  }
  const double above = p.z() - world.GroundHeight(p.x(), p.y());
  if (err > config.max_tracking_error_m || above < 0) {
    st->diverged = true;
    st->divergence = fmt::format(
        "t = {:.3f} s at ({:.1f}, {:.1f}, {:.1f}) m: {}", t, p.x(), p.y(), p.z(),
        above < 0 ? "below the terrain" : fmt::format("{:.1f} m off the reference", err));
    return true;
  }
  return false;
}

}  // namespace

FlightResult Fly(const World& world, const ReferenceTrajectory& ref, const FlightConfig& config,
                 const std::function<void(double)>& progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  const mjModel* m = world.physics_model();
  MjDataPtr data(mj_makeData(m));
  mjData* d = data.get();
  const UavConfig& uav = world.config().uav;
  const double dt = m->opt.timestep;
  const int body = mj_name2id(m, mjOBJ_BODY, "uav");

  StartInHover(m, ref, d);

  Controller controller(uav, config.gains);
  double thrust = uav.mass_kg * kGravity;  // rotors spun up for hover
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  const double duration = config.max_duration_s > 0
                              ? std::min(config.max_duration_s, ref.duration_s())
                              : ref.duration_s();
  const long steps = static_cast<long>(std::floor(duration / dt + 1e-9)) + 1;
  const double lag =
      uav.thrust_time_constant_s > 0 ? std::min(1.0, dt / uav.thrust_time_constant_s) : 1.0;

  FlightResult result;
  result.airframe.reserve(steps);
  FlightStats& st = result.stats;
  double sq_err = 0;
  const long report_every = std::max(1L, steps / 100);
  for (long k = 0; k < steps; ++k) {
    const double t = k * dt;
    const ControlState s = ReadState(d);
    const ReferenceSample r = ref.Sample(t);
    const ControlOutput u = controller.Compute(s, r, dt);
    st.tilt_limited_steps += u.tilt_limited;
    st.thrust_limited_steps += u.thrust_limited;
    thrust += lag * (u.thrust_n - thrust);  // rotor lag
    torque += lag * (u.torque_body - torque);
    ApplyWrench(uav, s, thrust, torque, body, d);
    mj_step(m, d);  // qacc now holds the acceleration of state k
    result.airframe.push_back(Airframe(s, t, d));

    const double err = (s.p - r.p).norm();
    sq_err += err * err;
    st.tracking_max_m = std::max(st.tracking_max_m, err);
    if (k % config.monitor_every == 0) MonitorProximity(world, uav, s.p, t, &st);
    if (Diverged(world, config, m, d, s.p, err, t, &st)) break;
    if (progress && k % report_every == 0) progress(static_cast<double>(k) / steps);
  }
  st.steps = static_cast<long>(result.airframe.size());
  result.truth = Attach(result.airframe, PayloadMount(world.config().payload_pitch_deg));
  st.sim_seconds = st.steps * dt;
  st.tracking_rms_m = st.steps ? std::sqrt(sq_err / st.steps) : 0.0;
  st.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  st.realtime_factor = st.wall_seconds > 0 ? st.sim_seconds / st.wall_seconds : 0.0;
  if (progress) progress(1.0);
  return result;
}

}  // namespace sylva::sim
