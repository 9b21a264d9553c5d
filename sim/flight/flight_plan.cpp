#include "sim/flight/flight_plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "sim/flight/loop_router.hpp"

namespace sylva::sim {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

// Samples a 2D polyline every `step` metres and lifts it to `height` above the terrain.
std::vector<Vector3d> OverTerrain(const World& w, const std::vector<Vector2d>& xy, double height,
                                  double step) {
  std::vector<Vector3d> out;
  for (std::size_t i = 0; i + 1 < xy.size(); ++i) {
    const Vector2d d = xy[i + 1] - xy[i];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / step)));
    for (int k = 0; k < n; ++k) {
      const Vector2d p = xy[i] + d * (static_cast<double>(k) / n);
      out.push_back({p.x(), p.y(), w.GroundHeight(p.x(), p.y()) + height});
    }
  }
  const Vector2d last = xy.back();
  out.push_back({last.x(), last.y(), w.GroundHeight(last.x(), last.y()) + height});
  return out;
}

ProfileConfig Profile(const FlightPlanConfig& c, double speed) {
  ProfileConfig p;
  p.speed_mps = speed;
  p.max_accel_mps2 = c.max_accel_mps2;
  p.max_lateral_accel_mps2 = c.max_lateral_accel_mps2;
  p.corner_radius_m = c.corner_radius_m;
  p.hover_s = c.hover_s;
  return p;
}

}  // namespace

Path LawnmowerPath(const World& w, const LawnmowerConfig& c) {
  const auto& f = w.forest();
  std::array<double, 4> a = c.area;
  if (a == std::array<double, 4>{0, 0, 0, 0}) {
    a = {-f.size_x / 2 + c.margin_m, -f.size_y / 2 + c.margin_m, f.size_x / 2 - c.margin_m,
         f.size_y / 2 - c.margin_m};
  }
  if (!(a[2] > a[0] && a[3] > a[1]))
    throw PlanError("lawnmower: the survey area is empty (forest too small for the margin?)");
  // Lines along `heading` across the rotated bounding box of the area, clipped to the area.
  const double th = c.heading_deg * M_PI / 180.0;
  const Vector2d u(std::cos(th), std::sin(th)), n(-std::sin(th), std::cos(th));
  const Vector2d centre(0.5 * (a[0] + a[2]), 0.5 * (a[1] + a[3]));
  const double hx = 0.5 * (a[2] - a[0]), hy = 0.5 * (a[3] - a[1]);
  const double half_u = std::abs(u.x()) * hx + std::abs(u.y()) * hy;
  const double half_n = std::abs(n.x()) * hx + std::abs(n.y()) * hy;
  const int lines =
      std::max(1, static_cast<int>(std::floor(2 * half_n / c.line_spacing_m + 1e-9)) + 1);
  const double first = -0.5 * (lines - 1) * c.line_spacing_m;
  std::vector<Vector2d> xy;
  for (int i = 0; i < lines; ++i) {
    const Vector2d mid = centre + n * (first + i * c.line_spacing_m);
    // Clip the infinite line mid + s u to the rectangle.
    double s0 = -half_u, s1 = half_u;
    for (int axis = 0; axis < 2; ++axis) {
      const double lo = axis == 0 ? a[0] : a[1], hi = axis == 0 ? a[2] : a[3];
      if (std::abs(u[axis]) < 1e-12) continue;
      double ta = (lo - mid[axis]) / u[axis], tb = (hi - mid[axis]) / u[axis];
      if (ta > tb) std::swap(ta, tb);
      s0 = std::max(s0, ta), s1 = std::min(s1, tb);
    }
    if (s1 <= s0) continue;
    const Vector2d p0 = mid + s0 * u, p1 = mid + s1 * u;
    if (i % 2 == 0)
      xy.insert(xy.end(), {p0, p1});
    else
      xy.insert(xy.end(), {p1, p0});
  }
  if (xy.size() < 2) throw PlanError("lawnmower: no survey line fits the area");
  return Path{OverTerrain(w, xy, c.altitude_m, 2.0), false};
}

Path WaypointPath(const World& w, const WaypointsConfig& c) {
  if (c.points.size() < 2) throw PlanError("waypoints: at least two points are needed");
  Path path;
  path.closed = c.closed;
  for (const Vector3d& p : c.points) {
    path.points.push_back(
        {p.x(), p.y(), c.z_above_ground ? w.GroundHeight(p.x(), p.y()) + p.z() : p.z()});
  }
  return path;
}

Path LoopPath(const World& w, const LoopConfig& c, double required) {
  const std::vector<Vector2d> xy = RouteLoop(w, c, required);
  std::vector<Vector2d> closed = xy;
  closed.push_back(xy.front());
  Path path{OverTerrain(w, closed, c.height_m, 0.5), true};
  path.points.pop_back();  // the closing point duplicates the first
  return path;
}

std::string PlanConflict::Describe(const World& w, double required_m) const {
  std::string what = "the terrain";
  if (object_id != 0) {
    const scenes::Object* o = w.forest().FindObject(object_id);
    what = fmt::format("object {} ({} {})", object_id,
                       o ? std::string(scenes::ClassName(o->cls)) : "?", o ? o->kind : "?");
    if (o && o->tree >= 0) what += fmt::format(" of tree {}", o->tree);
  }
  if (outside)
    return fmt::format("leaves the forest at ({:.1f}, {:.1f}, {:.1f}) m, t = {:.1f} s", where.x(),
                       where.y(), where.z(), t_s);
  if (object_id == 0 && distance_m < 0)
    return fmt::format(
        "goes {:.2f} m below the terrain at ({:.1f}, {:.1f}, {:.1f}) m, t = {:.1f} s", -distance_m,
        where.x(), where.y(), where.z(), t_s);
  return fmt::format(
      "passes {:.2f} m from {} at ({:.1f}, {:.1f}, {:.1f}) m, t = {:.1f} s (needs {:.2f} m)",
      distance_m, what, where.x(), where.y(), where.z(), t_s, required_m);
}

PlanConflict CheckPlan(const World& w, const ReferenceTrajectory& ref, double required_m) {
  const auto& f = w.forest();
  PlanConflict c;
  for (double t = 0; t <= ref.duration_s(); t += 0.05) {
    const Vector3d p = ref.Sample(t).p;
    if (std::abs(p.x()) > f.size_x / 2 || std::abs(p.y()) > f.size_y / 2) {
      return PlanConflict{true, t, p, 0, -1.0, true};
    }
    // Below the terrain nothing is near in Embree's sense: check the height above ground too.
    const double above = p.z() - w.GroundHeight(p.x(), p.y());
    if (above < required_m) return PlanConflict{true, t, p, 0, above};
    const NearestSurface s = w.rays().Nearest(p, required_m);
    if (s.found) return PlanConflict{true, t, p, s.object_id, s.distance};
  }
  return c;
}

ReferenceTrajectory PlanFlight(const World& w, const FlightPlanConfig& c) {
  if (std::string err = ValidatePlan(c); !err.empty()) throw PlanError(err);
  const double required = w.config().uav.radius_m + c.clearance_m;
  Path path;
  double speed = 0;
  if (c.plan == "lawnmower") {
    path = LawnmowerPath(w, c.lawnmower), speed = c.lawnmower.speed_mps;
  } else if (c.plan == "loop") {
    path = LoopPath(w, c.loop, required), speed = c.loop.speed_mps;
  } else {
    path = WaypointPath(w, c.waypoints), speed = c.waypoints.speed_mps;
  }
  if (speed > w.config().uav.max_speed_mps)
    throw PlanError(
        fmt::format("flight plan '{}': speed {:g} m/s exceeds the airframe's max_speed_mps {:g}",
                    c.plan, speed, w.config().uav.max_speed_mps));
  ProfileConfig profile = Profile(c, speed);
  ReferenceTrajectory ref;
  try {
    ref = ReferenceTrajectory(path, profile);
  } catch (const std::invalid_argument& e) {
    throw PlanError(fmt::format("flight plan '{}': {}", c.plan, e.what()));
  }
  PlanConflict conflict = CheckPlan(w, ref, required);
  // A routed loop hugs obstacles: rounding its corners less may be what it takes.
  while (conflict.found && c.plan == "loop" && profile.corner_radius_m > 0.3) {
    profile.corner_radius_m *= 0.5;
    try {
      ref = ReferenceTrajectory(path, profile);
    } catch (const std::invalid_argument& e) {
      throw PlanError(fmt::format("flight plan '{}': {}", c.plan, e.what()));
    }
    conflict = CheckPlan(w, ref, required);
  }
  if (conflict.found)
    throw PlanError(
        fmt::format("flight plan '{}' refused: it {}", c.plan, conflict.Describe(w, required)));
  return ref;
}

std::string ValidatePlan(const FlightPlanConfig& c) {
  if (c.plan != "lawnmower" && c.plan != "loop" && c.plan != "waypoints")
    return "plan: must be one of lawnmower, loop, waypoints";
  const auto& l = c.lawnmower;
  if (!(l.altitude_m >= 1 && l.altitude_m <= 500))
    return "lawnmower.altitude_m: must be in [1, 500]";
  if (!(l.speed_mps > 0 && l.speed_mps <= 20)) return "lawnmower.speed_mps: must be in (0, 20]";
  if (!(l.line_spacing_m >= 1 && l.line_spacing_m <= 500))
    return "lawnmower.line_spacing_m: must be in [1, 500]";
  if (!(l.margin_m >= 0)) return "lawnmower.margin_m: must be >= 0";
  const auto& p = c.loop;
  if (!(p.height_m >= 0.5 && p.height_m <= 100)) return "loop.height_m: must be in [0.5, 100]";
  if (!(p.speed_mps > 0 && p.speed_mps <= 10)) return "loop.speed_mps: must be in (0, 10]";
  if (!(p.length_m >= 10 && p.length_m <= 2000)) return "loop.length_m: must be in [10, 2000]";
  if (!(p.waypoints >= 4 && p.waypoints <= 64)) return "loop.waypoints: must be in [4, 64]";
  if (!(p.grid_m >= 0.1 && p.grid_m <= 2)) return "loop.grid_m: must be in [0.1, 2]";
  if (!(c.waypoints.speed_mps > 0 && c.waypoints.speed_mps <= 20))
    return "waypoints.speed_mps: must be in (0, 20]";
  if (c.plan == "waypoints" && c.waypoints.points.size() < 2)
    return "waypoints.points: needs at least two points";
  if (!(c.max_accel_mps2 > 0.05 && c.max_accel_mps2 <= 10))
    return "max_accel_mps2: must be in (0.05, 10]";
  if (!(c.max_lateral_accel_mps2 > 0.05 && c.max_lateral_accel_mps2 <= 10))
    return "max_lateral_accel_mps2: must be in (0.05, 10]";
  if (!(c.corner_radius_m >= 0.2 && c.corner_radius_m <= 50))
    return "corner_radius_m: must be in [0.2, 50]";
  if (!(c.hover_s >= 0 && c.hover_s <= 60)) return "hover_s: must be in [0, 60]";
  if (!(c.clearance_m >= 0 && c.clearance_m <= 20)) return "clearance_m: must be in [0, 20]";
  return {};
}

}  // namespace sylva::sim
