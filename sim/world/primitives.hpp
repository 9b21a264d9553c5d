#pragma once
// The exact geometry of the forest's primitives (MuJoCo's cylinder, capsule and ellipsoid, as
// scenes::Part gives them): bounding box, first ray intersection and closest surface point. The
// ray caster gives these to Embree as a user geometry, so the LiDAR, the GNSS lines of sight and
// the clearance queries see the true surfaces that MuJoCo's mj_ray sees, with no tessellation.

#include <Eigen/Core>

#include "scenes/forest.hpp"

namespace sylva::sim {

// A part in the form the queries use: one cache line, so that the ray caster's table of all parts
// stays in cache. Floats: Embree's rays are floats already (at 500 m, steps of 30 um).
struct alignas(64) Primitive {
  // World -> the part's frame (see scenes::Part). An ellipsoid's rows are divided by its semi-axes,
  // so that it maps the ellipsoid onto the unit sphere.
  Eigen::Matrix<float, 3, 3, Eigen::RowMajor> to_local =
      Eigen::Matrix<float, 3, 3, Eigen::RowMajor>::Identity();
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();  // world (m)
  float radius = 0, half_length = 0;                 // cylinder and capsule (m)
  scenes::Shape shape = scenes::Shape::kCylinder;
};
static_assert(sizeof(Primitive) == 64, "one cache line");

Primitive MakePrimitive(const scenes::Part& part);

struct Aabb {
  Eigen::Vector3d lower, upper;  // world (m)
};

// The tightest axis-aligned box around the solid.
Aabb Bounds(const Primitive& p);

struct PrimitiveHit {
  double t = 0;                                      // along `direction`, in its units
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // outward, world, not normalised
};

// The first crossing of the surface by origin + t * direction with t_min < t < t_max (from
// inside, the way out). `direction` need not be unit length. False when there is none.
bool Intersect(const Primitive& p, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
               double t_min, double t_max, PrimitiveHit* hit);

// A packet of n rays in Embree's layout (one array per field, a lane per ray). Embree's packets
// are as wide as its instruction set: 4 (SSE), 8 (AVX2), 16 (AVX-512).
struct RayPacket {
  int n;                               // lanes, 1 to 16
  const int* valid;                    // 0: skip the lane
  const float *org_x, *org_y, *org_z;  // world (m)
  const float *dir_x, *dir_y, *dir_z;
  const float *t_min, *t_max;
};

// Intersect for the lanes of a ray packet at once, in float SIMD (as Embree intersects its own
// triangles), for an ellipsoid or a cylinder: hit[i] (0 or 1: int, the floats' width, for the
// vectoriser) says whether lane i crosses the surface in (t_min, t_max), at t[i], for i < n.
// Packets of 4, 8 and 16 lanes run vectorised, any other width lane by lane. Discriminants come
// from cross products, not differences of squares, so that float keeps them: within 0.2 mm of
// Intersect at 200 m.
void IntersectEllipsoidPacket(const Primitive& p, const RayPacket& rays, int* hit, float* t);
void IntersectCylinderPacket(const Primitive& p, const RayPacket& rays, int* hit, float* t);

// The outward normal (world, not normalised) at a point of the surface.
Eigen::Vector3d SurfaceNormal(const Primitive& p, const Eigen::Vector3d& point);

// The point of the surface closest to `point`, inside the solid or out.
Eigen::Vector3d ClosestSurfacePoint(const Primitive& p, const Eigen::Vector3d& point);

}  // namespace sylva::sim
