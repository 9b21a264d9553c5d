#pragma once
// Small hand-made forests for sim tests: flat terrain and a few primitives at known places.

#include "scenes/forest.hpp"
#include "scenes/materials.hpp"

namespace sylva::sim::testing {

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

// Adds a vertical cylinder (a trunk) of `radius` from z = 0 to `height` at (x, y).
inline std::uint32_t AddTrunk(scenes::Forest* f, double x, double y, double radius, double height) {
  scenes::Object o;
  o.id = f->objects.empty() ? 1 : f->objects.back().id + 1;
  o.cls = scenes::SemanticClass::kTrunk;
  o.kind = "trunk";
  scenes::Part p;
  p.shape = scenes::Shape::kCylinder;
  p.pos = {x, y, height / 2};
  p.size = {radius, height / 2, 0};
  o.parts.push_back(p);
  f->objects.push_back(o);
  return o.id;
}

inline std::uint32_t AddEllipsoid(scenes::Forest* f, const Eigen::Vector3d& c, const Eigen::Vector3d& radii) {
  scenes::Object o;
  o.id = f->objects.empty() ? 1 : f->objects.back().id + 1;
  o.cls = scenes::SemanticClass::kCanopy;
  o.kind = "crown";
  scenes::Part p;
  p.shape = scenes::Shape::kEllipsoid;
  p.pos = c;
  p.size = radii;
  o.parts.push_back(p);
  f->objects.push_back(o);
  return o.id;
}

}  // namespace sylva::sim::testing
