#include "sim/world/tessellation.hpp"

#include <gtest/gtest.h>

#include <map>

namespace sylva::sim {
namespace {

using scenes::Part;
using scenes::Shape;

Part MakePart(Shape shape, const Eigen::Vector3d& size) {
  Part p;
  p.shape = shape;
  p.pos = {1, 2, 3};
  p.quat = scenes::QuatFromZAxis({1, 1, 0.5});
  p.size = size;
  return p;
}

// Every edge of a closed surface is shared by exactly two triangles, in opposite directions.
bool Watertight(const TriangleMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    for (int k = 0; k < 3; ++k) ++edges[{m.indices[3 * t + k], m.indices[3 * t + (k + 1) % 3]}];
  }
  for (const auto& [e, n] : edges) {
    if (n != 1 || !edges.count({e.second, e.first})) return false;
  }
  return true;
}

TEST(Tessellation, SidesBoundTheChordError) {
  const TessellationConfig c;
  for (double r : {0.05, 0.2, 0.5, 1.0, 2.0}) {
    const int n = SidesFor(r, c);
    if (n < c.max_sides) {
      EXPECT_LE(r * (1 - std::cos(M_PI / n)), c.max_error_m + 1e-12) << r;
    }
    EXPECT_GE(n, c.min_sides);
  }
  EXPECT_GT(SidesFor(1.0, c), SidesFor(0.1, c));  // big primitives get more facets
}

TEST(Tessellation, PrimitivesAreClosedAndTheirVerticesOnTheSurface) {
  const TessellationConfig c;
  for (Shape shape : {Shape::kCylinder, Shape::kCapsule, Shape::kEllipsoid}) {
    const Part p = MakePart(shape, shape == Shape::kEllipsoid ? Eigen::Vector3d(1.2, 0.8, 0.5)
                                                              : Eigen::Vector3d(0.3, 2.0, 0));
    TriangleMesh m;
    TessellatePart(p, c, &m);
    FinishMesh(&m);
    EXPECT_TRUE(Watertight(m)) << scenes::ShapeName(shape);
    const Eigen::Matrix3d R = p.quat.toRotationMatrix();
    for (std::size_t i = 0; i < m.num_vertices(); ++i) {
      const Eigen::Vector3d v(m.vertices[3 * i], m.vertices[3 * i + 1], m.vertices[3 * i + 2]);
      const Eigen::Vector3d l = R.transpose() * (v - p.pos);
      double implicit = 0;  // 0 on the surface
      if (shape == Shape::kEllipsoid) {
        implicit = l.cwiseQuotient(p.size).norm() - 1.0;
      } else if (shape == Shape::kCylinder) {
        implicit = std::max(std::hypot(l.x(), l.y()) - p.size[0], std::abs(l.z()) - p.size[1]);
      } else {
        const double dz = std::max(std::abs(l.z()) - p.size[1], 0.0);
        implicit = std::hypot(std::hypot(l.x(), l.y()), dz) - p.size[0];
      }
      EXPECT_NEAR(implicit, 0.0, 1e-5) << scenes::ShapeName(shape);  // float vertices
    }
  }
}

TEST(Tessellation, TerrainHasTwoTrianglesPerCell) {
  scenes::Terrain t;
  t.nx = 4, t.ny = 3, t.dx = t.dy = 2.0, t.x0 = t.y0 = -3;
  t.heights.assign(12, 1.5);
  const TriangleMesh m = TessellateTerrain(t);
  EXPECT_EQ(m.num_vertices(), 12u);
  EXPECT_EQ(m.num_triangles(), 2u * 3 * 2);
  EXPECT_FLOAT_EQ(m.vertices[2], 1.5f);
  EXPECT_FLOAT_EQ(m.vertices[3 * 11], 3.0f);  // last vertex x = x0 + 3 dx
}

}  // namespace
}  // namespace sylva::sim
