#include "sim/world/primitives.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace sylva::sim {
namespace {

using Eigen::Vector3d;
using scenes::Shape;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Where a line crosses a solid: entry at t_in, exit at t_out (t_in > t_out: it does not).
struct Span {
  double t_in = kInf, t_out = -kInf;
};

// The roots of a t^2 + 2 b t + c = 0 (a > 0) as a span, in the cancellation-free form.
Span QuadraticSpan(double a, double b, double c) {
  const double disc = b * b - a * c;
  if (!(disc >= 0)) return {};
  const double k = -(b + std::copysign(std::sqrt(disc), b));
  if (k == 0) return {0, 0};  // b = c = 0: the line touches at t = 0
  const double r0 = k / a, r1 = c / k;
  return {std::min(r0, r1), std::max(r0, r1)};
}

// The infinite cylinder x^2 + y^2 <= r^2 along the line o + t d (local frame).
Span SideSpan(const Vector3d& o, const Vector3d& d, double r) {
  const double a = d.x() * d.x() + d.y() * d.y();
  const double c = o.x() * o.x() + o.y() * o.y() - r * r;
  if (a == 0) return c <= 0 ? Span{-kInf, kInf} : Span{};
  return QuadraticSpan(a, o.x() * d.x() + o.y() * d.y(), c);
}

// The slab |z| <= h.
Span SlabSpan(const Vector3d& o, const Vector3d& d, double h) {
  if (d.z() == 0) return std::abs(o.z()) <= h ? Span{-kInf, kInf} : Span{};
  const double t0 = (-h - o.z()) / d.z(), t1 = (h - o.z()) / d.z();
  return {std::min(t0, t1), std::max(t0, t1)};
}

Span SphereSpan(const Vector3d& o, const Vector3d& d, const Vector3d& centre, double r) {
  const Vector3d oc = o - centre;
  return QuadraticSpan(d.squaredNorm(), oc.dot(d), oc.squaredNorm() - r * r);
}

// The span of the solid in the part's frame (an ellipsoid's: the unit sphere's), and for the
// cylinder, whether the entry and the exit are on its side (else on a cap).
Span LocalSpan(const Primitive& p, const Vector3d& o, const Vector3d& d, bool* side_in,
               bool* side_out) {
  const double r = p.radius, h = p.half_length;
  switch (p.shape) {
    case Shape::kEllipsoid:
      return QuadraticSpan(d.squaredNorm(), o.dot(d), o.squaredNorm() - 1);
    case Shape::kCylinder: {
      const Span side = SideSpan(o, d, r), slab = SlabSpan(o, d, h);
      *side_in = side.t_in > slab.t_in;
      *side_out = side.t_out < slab.t_out;
      return {std::max(side.t_in, slab.t_in), std::min(side.t_out, slab.t_out)};
    }
    case Shape::kCapsule: {
      // A convex union: its span runs from the first entry to the last exit of the parts it
      // crosses.
      Span s;
      const auto join = [&s](const Span& part) {
        if (part.t_in > part.t_out) return;
        s.t_in = std::min(s.t_in, part.t_in);
        s.t_out = std::max(s.t_out, part.t_out);
      };
      const Span side = SideSpan(o, d, r), slab = SlabSpan(o, d, h);
      join({std::max(side.t_in, slab.t_in), std::min(side.t_out, slab.t_out)});
      join(SphereSpan(o, d, Vector3d(0, 0, -h), r));
      join(SphereSpan(o, d, Vector3d(0, 0, h), r));
      return s;
    }
  }
  return {};
}

// An ellipsoid's rotation (world -> its frame) and semi-axes, taken back out of to_local.
void EllipsoidAxes(const Primitive& p, Eigen::Matrix3d* R_local_world, Vector3d* semi_axes) {
  const Eigen::Matrix3d M = p.to_local.cast<double>();
  for (int i = 0; i < 3; ++i) {
    (*semi_axes)[i] = 1.0 / M.row(i).norm();
    R_local_world->row(i) = M.row(i) * (*semi_axes)[i];
  }
}

// Eberly, "Distance from a point to an ellipse, an ellipsoid, or a hyperellipsoid" (2013): the
// root s of sum_i (n_i / (s + r_i))^2 = 1 by bisection, for semi-axes sorted e_0 >= ... >= e_last
// (r_i = (e_i / e_last)^2, n_i = r_i z_i, z_i = y_i / e_i, r_last = 1), with g = |z|^2 - 1.
template <int N>
double SquaredRoot(const std::array<double, N>& r, const std::array<double, N>& z, double g) {
  std::array<double, N> n;
  double len = 0;
  for (int i = 0; i < N; ++i) {
    n[i] = r[i] * z[i];
    len = std::hypot(len, n[i]);
  }
  double s0 = z[N - 1] - 1, s1 = g < 0 ? 0 : len - 1, s = 0;
  for (int it = 0; it < 1100; ++it) {  // bisection in doubles ends well before this
    s = 0.5 * (s0 + s1);
    if (s == s0 || s == s1) break;
    double f = -1;
    for (int i = 0; i < N; ++i) f += (n[i] / (s + r[i])) * (n[i] / (s + r[i]));
    if (f > 0) {
      s0 = s;
    } else if (f < 0) {
      s1 = s;
    } else {
      break;
    }
  }
  return s;
}

// Closest point x (first quadrant) of the ellipse with semi-axes e0 >= e1 to y0, y1 >= 0.
void ClosestOnEllipse(double e0, double e1, double y0, double y1, double* x0, double* x1) {
  if (y1 > 0) {
    if (y0 > 0) {
      const double z0 = y0 / e0, z1 = y1 / e1, g = z0 * z0 + z1 * z1 - 1;
      if (g == 0) {
        *x0 = y0, *x1 = y1;
        return;
      }
      const double r0 = (e0 / e1) * (e0 / e1);
      const double s = SquaredRoot<2>({r0, 1}, {z0, z1}, g);
      *x0 = r0 * y0 / (s + r0), *x1 = y1 / (s + 1);
    } else {
      *x0 = 0, *x1 = e1;
    }
    return;
  }
  const double numer0 = e0 * y0, denom0 = e0 * e0 - e1 * e1;
  if (numer0 < denom0) {
    const double xde0 = numer0 / denom0;
    *x0 = e0 * xde0, *x1 = e1 * std::sqrt(std::max(0.0, 1 - xde0 * xde0));
  } else {
    *x0 = e0, *x1 = 0;
  }
}

// The same for an ellipsoid, e0 >= e1 >= e2, y >= 0.
Vector3d ClosestOnEllipsoidSorted(const Vector3d& e, const Vector3d& y) {
  Vector3d x = Vector3d::Zero();
  if (y[2] > 0) {
    if (y[1] > 0) {
      if (y[0] > 0) {
        const Vector3d z = y.cwiseQuotient(e);
        const double g = z.squaredNorm() - 1;
        if (g == 0) return y;
        const double r0 = (e[0] / e[2]) * (e[0] / e[2]), r1 = (e[1] / e[2]) * (e[1] / e[2]);
        const double s = SquaredRoot<3>({r0, r1, 1}, {z[0], z[1], z[2]}, g);
        return {r0 * y[0] / (s + r0), r1 * y[1] / (s + r1), y[2] / (s + 1)};
      }
      x[0] = 0;
      ClosestOnEllipse(e[1], e[2], y[1], y[2], &x[1], &x[2]);
      return x;
    }
    x[1] = 0;
    if (y[0] > 0) {
      ClosestOnEllipse(e[0], e[2], y[0], y[2], &x[0], &x[2]);
    } else {
      x[0] = 0, x[2] = e[2];
    }
    return x;
  }
  const double denom0 = e[0] * e[0] - e[2] * e[2], denom1 = e[1] * e[1] - e[2] * e[2];
  const double numer0 = e[0] * y[0], numer1 = e[1] * y[1];
  if (numer0 < denom0 && numer1 < denom1) {
    const double xde0 = numer0 / denom0, xde1 = numer1 / denom1;
    const double discr = 1 - xde0 * xde0 - xde1 * xde1;
    if (discr > 0) return {e[0] * xde0, e[1] * xde1, e[2] * std::sqrt(discr)};
  }
  x[2] = 0;
  ClosestOnEllipse(e[0], e[1], y[0], y[1], &x[0], &x[1]);
  return x;
}

// Any semi-axes and any point: sort the axes, fold the point into the first octant, unfold.
Vector3d ClosestOnEllipsoid(const Vector3d& e, const Vector3d& q) {
  std::array<int, 3> axis{0, 1, 2};
  std::sort(axis.begin(), axis.end(), [&e](int a, int b) { return e[a] > e[b]; });
  Vector3d es, ys;
  for (int i = 0; i < 3; ++i) es[i] = e[axis[i]], ys[i] = std::abs(q[axis[i]]);
  const Vector3d xs = ClosestOnEllipsoidSorted(es, ys);
  Vector3d x = Vector3d::Zero();
  for (int i = 0; i < 3; ++i) x[axis[i]] = std::copysign(xs[i], q[axis[i]]);
  return x;
}

Vector3d ClosestOnCylinder(double r, double h, const Vector3d& q) {
  const double rho = std::hypot(q.x(), q.y());
  const Vector3d radial = rho > 0 ? Vector3d(q.x() / rho, q.y() / rho, 0) : Vector3d::UnitX();
  if (rho <= r && std::abs(q.z()) <= h) {  // inside: out through the nearer of side and cap
    if (r - rho < h - std::abs(q.z())) return Vector3d(r * radial.x(), r * radial.y(), q.z());
    return {q.x(), q.y(), std::copysign(h, q.z())};
  }
  const double rho_c = std::min(rho, r);
  return {rho_c * radial.x(), rho_c * radial.y(), std::clamp(q.z(), -h, h)};
}

Vector3d ClosestOnCapsule(double r, double h, const Vector3d& q) {
  const Vector3d axis_point(0, 0, std::clamp(q.z(), -h, h));
  const Vector3d v = q - axis_point;
  const double n = v.norm();
  return axis_point + r * (n > 0 ? Vector3d(v / n) : Vector3d::UnitX());
}

// The outward normal at q, a point of the surface in the part's frame (an ellipsoid's: of the
// unit sphere, whose gradient M^T q is the ellipsoid's in the world); `side`: a cylinder's side,
// else a cap.
Vector3d LocalNormal(const Primitive& p, const Vector3d& q, bool side) {
  switch (p.shape) {
    case Shape::kEllipsoid:
      return q;
    case Shape::kCylinder:
      return side ? Vector3d(q.x(), q.y(), 0) : Vector3d(0, 0, q.z());
    case Shape::kCapsule:
      return q - Vector3d(0, 0,
                          std::clamp(q.z(), -static_cast<double>(p.half_length),
                                     static_cast<double>(p.half_length)));
  }
  return q;
}

}  // namespace

Primitive MakePrimitive(const scenes::Part& part) {
  Primitive p;
  p.shape = part.shape;
  Eigen::Matrix3d M = part.quat.normalized().toRotationMatrix().transpose();
  if (part.shape == Shape::kEllipsoid) {
    M = part.size.cwiseInverse().asDiagonal() * M;
  } else {
    p.radius = static_cast<float>(part.size[0]);
    p.half_length = static_cast<float>(part.size[1]);
  }
  p.to_local = M.cast<float>();
  p.centre = part.pos.cast<float>();
  return p;
}

Aabb Bounds(const Primitive& p) {
  const Vector3d centre = p.centre.cast<double>();
  Vector3d half;
  if (p.shape == Shape::kEllipsoid) {
    Eigen::Matrix3d R;
    Vector3d e;
    EllipsoidAxes(p, &R, &e);
    for (int i = 0; i < 3; ++i) half[i] = R.col(i).cwiseProduct(e).norm();
  } else {
    const Eigen::Matrix3d R = p.to_local.cast<double>();
    const double r = p.radius, h = p.half_length;
    for (int i = 0; i < 3; ++i) {
      const double a = std::abs(R(2, i));  // the axis' world component i
      half[i] = h * a + (p.shape == Shape::kCapsule ? r : r * std::sqrt(std::max(0.0, 1 - a * a)));
    }
  }
  return {centre - half, centre + half};
}

bool Intersect(const Primitive& p, const Vector3d& origin, const Vector3d& direction, double t_min,
               double t_max, PrimitiveHit* hit) {
  const Eigen::Matrix3d M = p.to_local.cast<double>();
  const Vector3d o = M * (origin - p.centre.cast<double>()), d = M * direction;
  bool side_in = false, side_out = false;
  const Span s = LocalSpan(p, o, d, &side_in, &side_out);
  if (!(s.t_in <= s.t_out)) return false;
  bool side = side_in;
  double t = s.t_in;
  if (!(t > t_min)) {  // the origin is inside the solid or past it
    t = s.t_out;
    side = side_out;
  }
  if (!(t > t_min && t < t_max)) return false;
  hit->t = t;
  hit->normal = M.transpose() * LocalNormal(p, o + t * d, side);
  return true;
}

// The part's frame for the packet kernels, copied out of the Primitive: their stores could alias
// it, and it would be reloaded each lane.
struct LaneFrame {
  float m[3][3], c[3];
  explicit LaneFrame(const Primitive& p) {
    for (int r = 0; r < 3; ++r) {
      for (int k = 0; k < 3; ++k) m[r][k] = p.to_local(r, k);
      c[r] = p.centre[r];
    }
  }
  // Lane i of `rays` in the part's frame: origin lo, direction ld.
  void ToLocal(const RayPacket& rays, int i, float lo[3], float ld[3]) const {
    const float o[3] = {rays.org_x[i] - c[0], rays.org_y[i] - c[1], rays.org_z[i] - c[2]};
    const float d[3] = {rays.dir_x[i], rays.dir_y[i], rays.dir_z[i]};
    for (int r = 0; r < 3; ++r) {
      lo[r] = m[r][0] * o[0] + m[r][1] * o[1] + m[r][2] * o[2];
      ld[r] = m[r][0] * d[0] + m[r][1] * d[1] + m[r][2] * d[2];
    }
  }
};

// The kernels' bodies, over kLanes lanes (0: rays.n, lane by lane). Branch-free over the lanes,
// so that the compiler vectorises a fixed count (sqrt without errno: see CMakeLists.txt); inlined
// into each instruction set's build of the entry points below.
template <int kLanes>
[[gnu::always_inline]] inline void EllipsoidLanes(const Primitive& p, const RayPacket& rays,
                                                  int* hit, float* t) {
  const LaneFrame f(p);
  const int lanes = kLanes > 0 ? kLanes : rays.n;
  for (int i = 0; i < lanes; ++i) {
    // The ray in the unit sphere's frame: o + s d.
    float lo[3], ld[3];
    f.ToLocal(rays, i, lo, ld);
    const float lox = lo[0], loy = lo[1], loz = lo[2], ldx = ld[0], ldy = ld[1], ldz = ld[2];
    // a s^2 + 2 b s + c = 0, b^2 - a c = a - |o x d|^2 (Lagrange's identity).
    const float a = ldx * ldx + ldy * ldy + ldz * ldz;
    const float b = lox * ldx + loy * ldy + loz * ldz;
    const float c = lox * lox + loy * loy + loz * loz - 1;
    const float cx = loy * ldz - loz * ldy, cy = loz * ldx - lox * ldz, cz = lox * ldy - loy * ldx;
    const float disc = a - (cx * cx + cy * cy + cz * cz);
    const float root = std::sqrt(std::max(disc, 0.0f));
    const float k = -(b + std::copysign(root, b));
    const float r0 = k / a, r1 = c / k;
    const float t_in = std::min(r0, r1), t_out = std::max(r0, r1);
    const float t_min = rays.t_min[i], t_max = rays.t_max[i];
    const float ti = t_in > t_min ? t_in : t_out;
    t[i] = ti;
    // & not &&: no branches.
    hit[i] = (rays.valid[i] != 0) & (disc >= 0) & (k != 0) & (ti > t_min) & (ti < t_max);
  }
}

// The same for a cylinder: its side (a 2-D quadratic, the discriminant again by Lagrange's
// identity) against the slab of its caps; IEEE infinities give rays along or across the axis.
template <int kLanes>
[[gnu::always_inline]] inline void CylinderLanes(const Primitive& p, const RayPacket& rays,
                                                 int* hit, float* t) {
  const LaneFrame f(p);
  const float r = p.radius, h = p.half_length, inf = std::numeric_limits<float>::infinity();
  const int lanes = kLanes > 0 ? kLanes : rays.n;
  for (int i = 0; i < lanes; ++i) {
    float lo[3], ld[3];
    f.ToLocal(rays, i, lo, ld);
    const float lox = lo[0], loy = lo[1], loz = lo[2], ldx = ld[0], ldy = ld[1], ldz = ld[2];
    // The side, x^2 + y^2 <= r^2: a s^2 + 2 b s + c = 0 with b^2 - a c = a r^2 - (o x d)_z^2.
    const float a = ldx * ldx + ldy * ldy;
    const float b = lox * ldx + loy * ldy;
    const float c = lox * lox + loy * loy - r * r;
    const float cross = lox * ldy - loy * ldx;
    const float disc = a * r * r - cross * cross;
    const float root = std::sqrt(std::max(disc, 0.0f));
    const float k = -(b + std::copysign(root, b));
    const float s0 = k / a, s1 = c / k;
    // Each select on one comparison: the vectoriser takes no nested or combined conditions.
    const float s_lo = s0 < s1 ? s0 : s1, s_hi = s0 < s1 ? s1 : s0;
    float side_in = disc >= 0 ? s_lo : inf, side_out = disc >= 0 ? s_hi : -inf;
    // Along the axis (a = 0) the side holds the whole line or none of it.
    const float along_in = c <= 0 ? -inf : inf, along_out = c <= 0 ? inf : -inf;
    side_in = a > 0 ? side_in : along_in;
    side_out = a > 0 ? side_out : along_out;
    // The slab |z| <= h (across the axis, ldz = 0: both ends at -inf or +inf, or around the line).
    const float z0 = (-h - loz) / ldz, z1 = (h - loz) / ldz;
    const float t_in = std::max(side_in, std::min(z0, z1)),
                t_out = std::min(side_out, std::max(z0, z1));
    const float t_min = rays.t_min[i], t_max = rays.t_max[i];
    const float ti = t_in > t_min ? t_in : t_out;
    t[i] = ti;
    hit[i] = (rays.valid[i] != 0) & (t_in <= t_out) & (ti > t_min) & (ti < t_max);
  }
}

// One build per instruction set, picked when the library loads; each vectorises Embree's three
// packet widths.
__attribute__((target_clones("avx512f", "avx2", "default"))) void IntersectEllipsoidPacket(
    const Primitive& p, const RayPacket& rays, int* hit, float* t) {
  switch (rays.n) {
    case 16:
      return EllipsoidLanes<16>(p, rays, hit, t);
    case 8:
      return EllipsoidLanes<8>(p, rays, hit, t);
    case 4:
      return EllipsoidLanes<4>(p, rays, hit, t);
    default:
      return EllipsoidLanes<0>(p, rays, hit, t);
  }
}

__attribute__((target_clones("avx512f", "avx2", "default"))) void IntersectCylinderPacket(
    const Primitive& p, const RayPacket& rays, int* hit, float* t) {
  switch (rays.n) {
    case 16:
      return CylinderLanes<16>(p, rays, hit, t);
    case 8:
      return CylinderLanes<8>(p, rays, hit, t);
    case 4:
      return CylinderLanes<4>(p, rays, hit, t);
    default:
      return CylinderLanes<0>(p, rays, hit, t);
  }
}

Vector3d SurfaceNormal(const Primitive& p, const Vector3d& point) {
  const Eigen::Matrix3d M = p.to_local.cast<double>();
  const Vector3d q = M * (point - p.centre.cast<double>());
  // A cylinder's side or cap: whichever the point lies nearer to.
  const bool side =
      std::abs(std::hypot(q.x(), q.y()) - p.radius) < std::abs(std::abs(q.z()) - p.half_length);
  return M.transpose() * LocalNormal(p, q, side);
}

Vector3d ClosestSurfacePoint(const Primitive& p, const Vector3d& point) {
  const Vector3d x = point - p.centre.cast<double>();
  if (p.shape == Shape::kEllipsoid) {
    Eigen::Matrix3d R;
    Vector3d e;
    EllipsoidAxes(p, &R, &e);
    return R.transpose() * ClosestOnEllipsoid(e, R * x) + p.centre.cast<double>();
  }
  const Eigen::Matrix3d R = p.to_local.cast<double>();
  const Vector3d q = R * x;
  const Vector3d c = p.shape == Shape::kCylinder ? ClosestOnCylinder(p.radius, p.half_length, q)
                                                 : ClosestOnCapsule(p.radius, p.half_length, q);
  return R.transpose() * c + p.centre.cast<double>();
}

}  // namespace sylva::sim
