#include "sim/world/uav.hpp"

#include <fmt/format.h>

#include <cmath>

namespace sylva::sim {

std::string UavConfig::Validate() const {
  if (!(mass_kg > 0.1 && mass_kg <= 100)) return "mass_kg: must be in (0.1, 100]";
  if (!(inertia_kgm2.minCoeff() > 0 && inertia_kgm2.maxCoeff() <= 100))
    return "inertia_kgm2: all three moments must be in (0, 100] kg m^2";
  if (!(max_thrust_to_weight > 1.05 && max_thrust_to_weight <= 10))
    return "max_thrust_to_weight: must be in (1.05, 10] (the UAV must be able to climb)";
  if (!(max_tilt_deg >= 5 && max_tilt_deg <= 60)) return "max_tilt_deg: must be in [5, 60]";
  if (!(max_speed_mps > 0 && max_speed_mps <= 40)) return "max_speed_mps: must be in (0, 40]";
  if (!(drag_linear >= 0 && drag_linear <= 100)) return "drag_linear: must be in [0, 100] N s/m";
  if (!(drag_quadratic >= 0 && drag_quadratic <= 100))
    return "drag_quadratic: must be in [0, 100] N s^2/m^2";
  if (!(thrust_time_constant_s >= 0 && thrust_time_constant_s <= 0.5))
    return "thrust_time_constant_s: must be in [0, 0.5]";
  if (!(max_torque_nm > 0 && max_torque_nm <= 1000)) return "max_torque_nm: must be in (0, 1000]";
  if (!(radius_m > 0.05 && radius_m <= 5)) return "radius_m: must be in (0.05, 5]";
  return {};
}

std::string UavPhysicsMjcf(const UavConfig& u, double dt_s) {
  return fmt::format(R"(<mujoco model="sylva_uav_physics">
  <option timestep="{:.9g}" gravity="0 0 {:.9g}" integrator="Euler">
    <flag contact="disable"/>
  </option>
  <worldbody>
    <body name="uav" pos="0 0 0">
      <freejoint name="uav_free"/>
      <inertial pos="0 0 0" mass="{:.9g}" diaginertia="{:.9g} {:.9g} {:.9g}"/>
      <geom type="sphere" size="{:.6g}" contype="0" conaffinity="0" rgba="0.2 0.2 0.2 0.3"/>
    </body>
  </worldbody>
</mujoco>
)",
                     dt_s, -kGravity, u.mass_kg, u.inertia_kgm2.x(), u.inertia_kgm2.y(),
                     u.inertia_kgm2.z(), u.radius_m);
}

std::string UavVisualMjcf(const UavConfig& u, double payload_pitch_deg) {
  const double arm = 0.8 * u.radius_m;
  std::string arms;
  for (int k = 0; k < 6; ++k) {
    const double a = k * M_PI / 3 + M_PI / 6;
    arms += fmt::format(
        "      <geom type=\"capsule\" fromto=\"0 0 0 {0:.4g} {1:.4g} 0\" size=\"0.02\" rgba=\"0.1 "
        "0.1 0.1 1\" group=\"3\" contype=\"0\" conaffinity=\"0\"/>\n"
        "      <geom type=\"cylinder\" pos=\"{0:.4g} {1:.4g} 0.05\" size=\"{2:.4g} 0.005\" "
        "rgba=\"0.3 0.3 0.3 0.5\" group=\"3\" contype=\"0\" conaffinity=\"0\"/>\n",
        arm * std::cos(a), arm * std::sin(a), 0.25 * u.radius_m);
  }
  const double pitch = payload_pitch_deg * M_PI / 180.0;
  return fmt::format(R"(    <body name="uav" mocap="true" pos="0 0 0">
      <geom type="box" size="0.18 0.18 0.06" rgba="0.15 0.15 0.15 1" group="3" contype="0" conaffinity="0"/>
{}      <body name="payload" pos="0.15 0 -0.12" quat="{:.9g} 0 {:.9g} 0">
        <geom type="box" size="0.08 0.12 0.06" rgba="0.8 0.5 0.1 1" group="3" contype="0" conaffinity="0"/>
      </body>
    </body>
)",
                     arms, std::cos(pitch / 2), std::sin(pitch / 2));
}

Eigen::Isometry3d PayloadMount(double pitch_deg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      Eigen::AngleAxisd(pitch_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.15, 0, -0.12);
  return T;
}

}  // namespace sylva::sim
