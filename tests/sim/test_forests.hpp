#pragma once
// Small hand-made forests for sim tests (flat terrain, a few primitives at known places) and
// synthetic 1 kHz trajectories.

#include "scenes/forest.hpp"
#include "scenes/materials.hpp"
#include "sim/flight/ground_truth.hpp"
#include "sim/world/world.hpp"

namespace sylva::sim::testing {

// A world without the MuJoCo render model (most sim tests need only Embree and physics).
inline WorldConfig NoRender() {
  WorldConfig c;
  c.build_render_model = false;
  return c;
}

// A flat 40 x 40 m forest (terrain at z = 0) with no objects.
inline scenes::Forest FlatForest(double size = 40.0) {
  scenes::Forest f;
  f.stand = "test";
  f.size_x = f.size_y = size;
  f.materials = scenes::MaterialLibrary();
  scenes::Terrain& t = f.terrain;
  t.nx = t.ny = static_cast<int>(size) + 1;
  t.dx = t.dy = 1.0;
  t.x0 = t.y0 = -size / 2;
  t.heights.assign(static_cast<std::size_t>(t.nx) * t.ny, 0.0);
  return f;
}

// Appends a one-part object; returns its instance id.
inline std::uint32_t AddObject(scenes::Forest* f, scenes::SemanticClass cls, const char* kind,
                               const scenes::Part& part) {
  scenes::Object o;
  o.id = f->objects.empty() ? 1 : f->objects.back().id + 1;
  o.cls = cls;
  o.kind = kind;
  o.parts.push_back(part);
  f->objects.push_back(o);
  return o.id;
}

// A vertical cylinder (a trunk) of `radius` from z = 0 to `height` at (x, y).
inline std::uint32_t AddTrunk(scenes::Forest* f, double x, double y, double radius, double height) {
  return AddObject(
      f, scenes::SemanticClass::kTrunk, "trunk",
      scenes::SegmentPart(scenes::Shape::kCylinder, {x, y, 0}, {x, y, height}, radius, 0));
}

inline std::uint32_t AddEllipsoid(scenes::Forest* f, const Eigen::Vector3d& c,
                                  const Eigen::Vector3d& radii) {
  return AddObject(f, scenes::SemanticClass::kCanopy, "crown",
                   scenes::EllipsoidPart(c, radii, 0, 0));
}

// A level body moving at constant velocity `v` from `p0`, sampled at 1 kHz for `seconds`.
inline Trajectory Straight(const Eigen::Vector3d& p0, const Eigen::Vector3d& v, double seconds) {
  Trajectory t;
  for (int i = 0; i <= static_cast<int>(seconds * 1000); ++i) {
    BodyState s;
    s.t_ns = i * 1'000'000LL;
    s.p_world_body = p0 + v * (i * 1e-3);
    s.v_world = v;
    t.push_back(s);
  }
  return t;
}

inline Trajectory Hover(const Eigen::Vector3d& p, double seconds) {
  return Straight(p, Eigen::Vector3d::Zero(), seconds);
}

// A camera at `position` looking along +x: OpenCV axes x right = -y, y down = -z, z forward = +x.
inline Eigen::Isometry3d LookingEast(const Eigen::Vector3d& position = Eigen::Vector3d(0, 0, 2)) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = Eigen::Vector3d(0, -1, 0);
  T.linear().col(1) = Eigen::Vector3d(0, 0, -1);
  T.linear().col(2) = Eigen::Vector3d(1, 0, 0);
  T.translation() = position;
  return T;
}

}  // namespace sylva::sim::testing
