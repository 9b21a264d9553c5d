#include "sim/world/primitives.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include "random/rng.hpp"

namespace sylva::sim {
namespace {

using Eigen::Vector3d;
using scenes::Shape;

// One of each shape, tilted, off the origin, with unequal axes for the ellipsoid.
std::vector<scenes::Part> Parts() {
  std::vector<scenes::Part> parts(3);
  parts[0].shape = Shape::kCylinder, parts[0].size = {0.3, 1.5, 0};
  parts[1].shape = Shape::kCapsule, parts[1].size = {0.4, 0.8, 0};
  parts[2].shape = Shape::kEllipsoid, parts[2].size = {1.2, 0.7, 0.4};
  for (auto& p : parts) {
    p.pos = {1, -2, 3};
    p.quat = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vector3d(1, 2, 0.5).normalized()));
  }
  return parts;
}

// Negative inside, zero on the surface, positive outside (part frame).
double Implicit(const scenes::Part& p, const Vector3d& l) {
  const double rho = std::hypot(l.x(), l.y());
  switch (p.shape) {
    case Shape::kCylinder:
      return std::max(rho - p.size[0], std::abs(l.z()) - p.size[1]);
    case Shape::kCapsule:
      return std::hypot(rho, std::max(std::abs(l.z()) - p.size[1], 0.0)) - p.size[0];
    case Shape::kEllipsoid:
      return l.cwiseQuotient(p.size).norm() - 1;
  }
  return 0;
}

Vector3d Local(const scenes::Part& p, const Vector3d& world) {
  return p.quat.toRotationMatrix().transpose() * (world - p.pos);
}

// Points on the surface on a grid of about n x n, in world coordinates.
std::vector<Vector3d> SurfaceSamples(const scenes::Part& p, int n) {
  std::vector<Vector3d> local;
  const double r = p.size[0], h = p.size[1];
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double u = static_cast<double>(i) / n, phi = 2 * M_PI * j / n;
      const Vector3d ring(std::cos(phi), std::sin(phi), 0);
      if (p.shape == Shape::kEllipsoid) {
        const double lat = M_PI * (u - 0.5);
        local.push_back(Vector3d(std::cos(lat) * ring.x(), std::cos(lat) * ring.y(), std::sin(lat))
                            .cwiseProduct(p.size));
        continue;
      }
      local.push_back(r * ring + Vector3d(0, 0, h * (2 * u - 1)));  // the side
      if (p.shape == Shape::kCylinder) {
        for (double z : {-h, h}) local.push_back(r * u * ring + Vector3d(0, 0, z));  // the caps
      } else {
        const double lat = M_PI / 2 * u;
        for (double z : {-1.0, 1.0}) {
          local.push_back(r * std::cos(lat) * ring + Vector3d(0, 0, z * (h + r * std::sin(lat))));
        }
      }
    }
  }
  std::vector<Vector3d> world;
  for (const Vector3d& l : local) world.push_back(p.quat.toRotationMatrix() * l + p.pos);
  return world;
}

TEST(Primitives, TheBoundsAreTheTightestBoxAroundTheSolid) {
  for (const scenes::Part& part : Parts()) {
    const Aabb b = Bounds(MakePrimitive(part));
    Vector3d lo = Vector3d::Constant(1e9), hi = Vector3d::Constant(-1e9);
    for (const Vector3d& s : SurfaceSamples(part, 400)) {
      EXPECT_TRUE((s.array() >= b.lower.array() - 1e-6).all() &&
                  (s.array() <= b.upper.array() + 1e-6).all())
          << scenes::ShapeName(part.shape);
      lo = lo.cwiseMin(s), hi = hi.cwiseMax(s);
    }
    // The sampled surface reaches each face of the box, to the grid's spacing.
    EXPECT_LT((lo - b.lower).cwiseAbs().maxCoeff(), 2e-3) << scenes::ShapeName(part.shape);
    EXPECT_LT((hi - b.upper).cwiseAbs().maxCoeff(), 2e-3) << scenes::ShapeName(part.shape);
  }
}

// Against a march along the ray in 1 mm steps: the hit is where the ray first crosses the surface,
// and a miss never enters the solid; the normal is the implicit function's gradient.
TEST(Primitives, ARayStopsWhereItFirstCrossesTheSurface) {
  random::Rng rng(3, "primitives_test.rays");
  for (const scenes::Part& part : Parts()) {
    const Primitive prim = MakePrimitive(part);
    int hits = 0, from_inside = 0;
    for (int i = 0; i < 400; ++i) {
      // Origins around the part, one in four near its centre (inside each of these parts);
      // directions aimed near the centre, not unit length.
      const double spread = i % 4 == 0 ? 0.15 : 2.5;
      const Vector3d o =
          part.pos + Vector3d(rng.Uniform(-spread, spread), rng.Uniform(-spread, spread),
                              rng.Uniform(-spread, spread));
      const Vector3d aim =
          part.pos + Vector3d(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
      const Vector3d d = (aim - o) * rng.Uniform(0.5, 2.0);
      const double step = 0.001 / d.norm();
      const double t_max = 6.0 / d.norm();
      const bool inside = Implicit(part, Local(part, o)) < 0;
      double t_march = -1;
      for (double t = step; t < t_max; t += step) {
        if ((Implicit(part, Local(part, o + t * d)) < 0) != inside) {
          t_march = t;
          break;
        }
      }
      PrimitiveHit h;
      const bool hit = Intersect(prim, o, d, 0.0, t_max, &h);
      ASSERT_EQ(hit, t_march > 0) << scenes::ShapeName(part.shape) << " ray " << i;
      if (!hit) continue;
      ++hits, from_inside += inside;
      EXPECT_NEAR(h.t, t_march, step) << scenes::ShapeName(part.shape) << " ray " << i;
      const Vector3d q = o + h.t * d;
      EXPECT_NEAR(Implicit(part, Local(part, q)), 0.0, 1e-6);  // the primitive's float frame
      const double e = 1e-6;
      Vector3d grad;
      for (int k = 0; k < 3; ++k) {
        const Vector3d dk = e * Vector3d::Unit(k);
        grad[k] = Implicit(part, Local(part, q + dk)) - Implicit(part, Local(part, q - dk));
      }
      // At a cylinder's rim the gradient is one-sided: compare away from edges only.
      if (grad.norm() > 0) {
        EXPECT_GT(h.normal.normalized().dot(grad.normalized()), 0.999)
            << scenes::ShapeName(part.shape);
      }
      // Hits beyond t_max or before t_min do not count.
      EXPECT_FALSE(Intersect(prim, o, d, 0.0, h.t * 0.999, &h));
    }
    EXPECT_GT(hits, 150) << scenes::ShapeName(part.shape);
    EXPECT_GT(from_inside, 50) << scenes::ShapeName(part.shape);
  }
}

TEST(Primitives, FromInsideARayLeavesAndPastTMinItSeesOnlyTheFarSide) {
  scenes::Part p;
  p.shape = Shape::kEllipsoid, p.size = {2, 1, 1}, p.pos = {10, 0, 0};
  const Primitive prim = MakePrimitive(p);
  PrimitiveHit h;
  ASSERT_TRUE(Intersect(prim, {0, 0, 0}, {1, 0, 0}, 0.0, 100.0, &h));
  EXPECT_NEAR(h.t, 8.0, 1e-12);
  EXPECT_NEAR(h.normal.normalized().x(), -1.0, 1e-12);
  ASSERT_TRUE(Intersect(prim, {0, 0, 0}, {1, 0, 0}, 9.0, 100.0, &h));
  EXPECT_NEAR(h.t, 12.0, 1e-12);
  EXPECT_NEAR(h.normal.normalized().x(), 1.0, 1e-12);
  ASSERT_TRUE(
      Intersect(prim, {10, 0, 0}, {0, 0, -0.5}, 0.0, 100.0, &h));  // from the centre, half speed
  EXPECT_NEAR(h.t, 2.0, 1e-12);
  EXPECT_FALSE(Intersect(prim, {0, 0, 0}, {-1, 0, 0}, 0.0, 100.0, &h));
  EXPECT_FALSE(Intersect(prim, {0, 0, 0}, {1, 0, 0}, 0.0, 7.5, &h));
}

// A packet of up to 16 rays in Embree's layout, filled lane by lane.
struct Packet {
  std::vector<float> field[8];  // org x y z, dir x y z, t_min, t_max
  int valid[16] = {};
  void Add(const Vector3d& o, const Vector3d& d, double t_max, bool on) {
    valid[field[0].size()] = on ? -1 : 0;
    for (int k = 0; k < 3; ++k)
      field[k].push_back(static_cast<float>(o[k])),
          field[3 + k].push_back(static_cast<float>(d[k]));
    field[6].push_back(0.0f), field[7].push_back(static_cast<float>(t_max));
  }
  RayPacket Lanes() const {
    return {static_cast<int>(field[0].size()),
            valid,
            field[0].data(),
            field[1].data(),
            field[2].data(),
            field[3].data(),
            field[4].data(),
            field[5].data(),
            field[6].data(),
            field[7].data()};
  }
};

// The float packet kernels against the double Intersect, for rays from 1 m to 200 m away, some
// from inside, with lanes switched off and windows that cut hits off; for the cylinder also rays
// along and across its axis (IEEE infinities). Packets of Embree's widths (16, 8, 4: AVX-512, AVX2,
// SSE) and of an odd one (lane by lane).
TEST(Primitives, ThePacketKernelsAgreeWithIntersectTo0p2Millimetre) {
  constexpr int kWidths[] = {16, 8, 4, 5};
  for (const scenes::Part& part : {Parts()[2], Parts()[0]}) {
    const Primitive prim = MakePrimitive(part);
    const Vector3d axis = part.quat.toRotationMatrix().col(2);
    random::Rng rng(7, "primitives_test.packets");
    int hits = 0, cut = 0;
    for (int packet = 0; packet < 800; ++packet) {
      Packet packet_rays;
      const int width = kWidths[packet % 4];
      std::vector<Vector3d> o(width), d(width);
      const double reach = std::pow(10.0, rng.Uniform(0, 2.3));  // 1 to 200 m
      for (int i = 0; i < width; ++i) {
        o[i] = part.pos + reach * Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
        if (i == 0) o[i] = part.pos + Vector3d(0.1, 0, 0);  // inside
        const Vector3d aim = part.pos + Vector3d(rng.Uniform(-1.3, 1.3), rng.Uniform(-0.8, 0.8),
                                                 rng.Uniform(-0.5, 0.5));
        d[i] = (aim - o[i]).normalized();
        if (i == 1)
          d[i] = axis, o[i] = part.pos - 5 * axis + 0.1 * axis.unitOrthogonal();  // along the axis
        if (i == 2)
          d[i] = axis.unitOrthogonal(), o[i] = part.pos - 5 * d[i] + 0.2 * axis;  // across it
        o[i] = o[i].cast<float>().cast<double>(),
        d[i] = d[i].cast<float>().cast<double>();  // what the packet holds
        const double t_max =
            i % 5 == 4 ? 0.5 * (o[i] - part.pos).norm() : 1e30;  // ends short: no hit
        packet_rays.Add(o[i], d[i], t_max, i % 7 != 3);
      }
      const RayPacket lanes = packet_rays.Lanes();
      const int* valid = packet_rays.valid;
      const std::vector<float>& t_maxes = packet_rays.field[7];
      int hit[16];
      float t[16];
      std::fill_n(hit, 16, -7);  // lanes past the width stay untouched
      if (part.shape == Shape::kEllipsoid) {
        IntersectEllipsoidPacket(prim, lanes, hit, t);
      } else {
        IntersectCylinderPacket(prim, lanes, hit, t);
      }
      for (int i = width; i < 16; ++i) EXPECT_EQ(hit[i], -7) << "lane " << i << " of " << width;
      for (int i = 0; i < width; ++i) {
        PrimitiveHit h;
        const bool want = valid[i] != 0 && Intersect(prim, o[i], d[i], 0.0, t_maxes[i], &h);
        const std::string where = std::string(scenes::ShapeName(part.shape)) + " packet " +
                                  std::to_string(packet) + " lane " + std::to_string(i);
        // A ray that only grazes the surface (or a cylinder's rim) may go either way in float.
        if (want != (hit[i] != 0)) {
          const Vector3d q = o[i] + (want ? h.t : t[i]) * d[i];
          const Vector3d n = want ? h.normal : SurfaceNormal(prim, q);
          const Vector3d l = Local(part, q);
          const bool rim =
              part.shape == Shape::kCylinder && std::abs(std::abs(l.z()) - part.size[1]) < 1e-3;
          EXPECT_TRUE(rim || std::abs(n.normalized().dot(d[i])) < 1e-2) << where;
          continue;
        }
        if (!want) {
          cut += valid[i] != 0 && i % 5 == 4;
          continue;
        }
        ++hits;
        EXPECT_NEAR(t[i], h.t, 2e-4) << where << " at " << h.t << " m";
        EXPECT_GT(SurfaceNormal(prim, o[i] + h.t * d[i]).normalized().dot(h.normal.normalized()),
                  1 - 1e-6)
            << where;
      }
    }
    EXPECT_GT(hits, 2000) << scenes::ShapeName(part.shape);
    EXPECT_GT(cut, 300) << scenes::ShapeName(part.shape);
  }
}

// An upright cylinder and rays exactly along its axis (no side quadratic) and exactly across it
// (no slab crossing): the packet kernel's infinities give Intersect's answers.
TEST(Primitives, TheCylinderPacketTakesRaysAlongAndAcrossItsAxis) {
  scenes::Part stick;
  stick.shape = Shape::kCylinder, stick.size = {0.5, 2, 0}, stick.pos = {0, 0, 0};
  const Primitive prim = MakePrimitive(stick);
  // Lane: origin, direction, expected t (0: none).
  const struct {
    Vector3d o, d;
    double t;
  } cases[] = {
      {{0.2, 0, -5}, {0, 0, 1}, 3.0},  // along the axis, through the bottom cap
      {{0.7, 0, -5}, {0, 0, 1}, 0},    // along it, beside the cylinder
      {{0.2, 0, 0}, {0, 0, 1}, 2.0},   // along it from inside: out of the top cap
      {{-5, 0, 1}, {1, 0, 0}, 4.5},    // across it, through the side
      {{-5, 0, 2.5}, {1, 0, 0}, 0},    // across it, above the top cap
      {{0, 0, 1}, {0, 1, 0}, 0.5},     // across it from inside
  };
  Packet packet;
  for (int i = 0; i < 16; ++i) packet.Add(cases[i % 6].o, cases[i % 6].d, 100.0, true);
  const RayPacket lanes = packet.Lanes();
  int hit[16];
  float t[16];
  IntersectCylinderPacket(prim, lanes, hit, t);
  for (int i = 0; i < 16; ++i) {
    const auto& c = cases[i % 6];
    PrimitiveHit h;
    EXPECT_EQ(Intersect(prim, c.o, c.d, 0.0, 100.0, &h), c.t > 0) << i;
    ASSERT_EQ(hit[i] != 0, c.t > 0) << i;
    if (c.t > 0) {
      EXPECT_NEAR(t[i], c.t, 1e-6) << i;
    }
  }
}

// Against a dense sampling of the surface: no sample is closer than the answer, which lies on the
// surface, for points inside the solid and out.
TEST(Primitives, TheClosestSurfacePointIsNoFartherThanAnySurfaceSample) {
  random::Rng rng(5, "primitives_test.closest");
  for (const scenes::Part& part : Parts()) {
    const Primitive prim = MakePrimitive(part);
    const std::vector<Vector3d> samples = SurfaceSamples(part, 300);
    int inside = 0;
    for (int i = 0; i < 60; ++i) {
      const double spread = i % 3 == 0 ? 0.3 : 1.5;  // one in three near the centre
      const Vector3d x =
          part.pos + Vector3d(rng.Uniform(-spread, spread), rng.Uniform(-spread, spread),
                              rng.Uniform(-spread, spread));
      inside += Implicit(part, Local(part, x)) < 0;
      const Vector3d c = ClosestSurfacePoint(prim, x);
      EXPECT_NEAR(Implicit(part, Local(part, c)), 0.0, 1e-6) << scenes::ShapeName(part.shape);
      double best = 1e9;
      for (const Vector3d& s : samples) best = std::min(best, (s - x).norm());
      const double d = (c - x).norm();
      EXPECT_LE(d, best + 1e-6) << scenes::ShapeName(part.shape) << " point " << i;
      EXPECT_GE(d, best - 0.02) << scenes::ShapeName(part.shape) << " point "
                                << i;  // the grid's spacing
    }
    EXPECT_GT(inside, 10) << scenes::ShapeName(part.shape);
  }
}

TEST(Primitives, TheClosestPointOfASphereOrAnAxisPointIsExact) {
  scenes::Part ball;
  ball.shape = Shape::kEllipsoid, ball.size = {1, 1, 1};
  const Primitive sphere = MakePrimitive(ball);
  EXPECT_NEAR((ClosestSurfacePoint(sphere, {3, 4, 0}) - Vector3d(0.6, 0.8, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(ClosestSurfacePoint(sphere, {0, 0, 0}).norm(), 1.0, 1e-12);  // the centre: any point
  scenes::Part stick;
  stick.shape = Shape::kCylinder, stick.size = {0.5, 2, 0};
  const Primitive cyl = MakePrimitive(stick);
  EXPECT_NEAR((ClosestSurfacePoint(cyl, {0, 0, 1.8}) - Vector3d(0, 0, 2)).norm(), 0.0,
              1e-12);  // the cap
  EXPECT_NEAR((ClosestSurfacePoint(cyl, {0.2, 0, 0}) - Vector3d(0.5, 0, 0)).norm(), 0.0,
              1e-12);  // the side
  EXPECT_NEAR((ClosestSurfacePoint(cyl, {2, 0, 3}) - Vector3d(0.5, 0, 2)).norm(), 0.0,
              1e-12);  // the rim
}

}  // namespace
}  // namespace sylva::sim
