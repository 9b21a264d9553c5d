#include "sim/world/tessellation.hpp"

#include <algorithm>
#include <cmath>

namespace sylva::sim {
namespace {

using Eigen::Vector3d;

std::uint32_t AddVertex(const Vector3d& v, TriangleMesh* m) {
  const auto index = static_cast<std::uint32_t>(m->vertices.size() / 3);
  m->vertices.push_back(static_cast<float>(v.x()));
  m->vertices.push_back(static_cast<float>(v.y()));
  m->vertices.push_back(static_cast<float>(v.z()));
  return index;
}

void AddTriangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, TriangleMesh* m) {
  m->indices.insert(m->indices.end(), {a, b, c});
}

// A closed surface of revolution given by rings of (z, radius) in the local frame, from bottom
// to top; rings of radius 0 are poles (one vertex). `scale` stretches local x, y (ellipsoids).
void Revolve(const std::vector<std::pair<double, double>>& rings, int sides, const Vector3d& scale,
             const Eigen::Matrix3d& R, const Vector3d& t, TriangleMesh* m) {
  std::vector<std::vector<std::uint32_t>> ids;
  for (const auto& [z, r] : rings) {
    std::vector<std::uint32_t> ring;
    const int n = r == 0 ? 1 : sides;
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / sides;
      const Vector3d local(scale.x() * r * std::cos(a), scale.y() * r * std::sin(a), scale.z() * z);
      ring.push_back(AddVertex(R * local + t, m));
    }
    ids.push_back(ring);
  }
  for (std::size_t i = 0; i + 1 < ids.size(); ++i) {
    const auto& lo = ids[i];
    const auto& hi = ids[i + 1];
    for (int k = 0; k < sides; ++k) {
      const int k1 = (k + 1) % sides;
      if (lo.size() == 1) {
        AddTriangle(lo[0], hi[k1], hi[k], m);
      } else if (hi.size() == 1) {
        AddTriangle(lo[k], lo[k1], hi[0], m);
      } else {
        AddTriangle(lo[k], lo[k1], hi[k1], m);
        AddTriangle(lo[k], hi[k1], hi[k], m);
      }
    }
  }
}

}  // namespace

int SidesFor(double r, const TessellationConfig& c) {
  if (r <= c.max_error_m) return c.min_sides;
  const int n = static_cast<int>(std::ceil(M_PI / std::acos(1.0 - c.max_error_m / r)));
  return std::clamp(n, c.min_sides, c.max_sides);
}

void TessellatePart(const scenes::Part& p, const TessellationConfig& c, TriangleMesh* m) {
  const Eigen::Matrix3d R = p.quat.toRotationMatrix();
  std::vector<std::pair<double, double>> rings;
  switch (p.shape) {
    case scenes::Shape::kCylinder: {
      const double r = p.size[0], h = p.size[1];
      rings = {{-h, 0}, {-h, r}, {h, r}, {h, 0}};
      Revolve(rings, SidesFor(r, c), Vector3d::Ones(), R, p.pos, m);
      break;
    }
    case scenes::Shape::kCapsule: {
      const double r = p.size[0], h = p.size[1];
      const int sides = SidesFor(r, c);
      TessellationConfig half = c;
      half.max_error_m = 0.5 * c.max_error_m;
      const int n = std::max(1, SidesFor(r, half) / 4);  // latitude rings per hemispherical cap
      rings.push_back({-h - r, 0});
      for (int i = 1; i <= n; ++i) {
        const double a = M_PI / 2 * (1.0 - static_cast<double>(i) / n);  // from the pole down to 0
        rings.push_back({-h - r * std::sin(a), r * std::cos(a)});
      }
      for (int i = 0; i < n; ++i) {
        const double a = M_PI / 2 * static_cast<double>(i) / n;
        if (i == 0) {
          rings.push_back({h, r});
        } else {
          rings.push_back({h + r * std::sin(a), r * std::cos(a)});
        }
      }
      rings.push_back({h + r, 0});
      Revolve(rings, sides, Vector3d::Ones(), R, p.pos, m);
      break;
    }
    case scenes::Shape::kEllipsoid: {
      // Two directions of curvature: each gets half the error budget, so that the centre of a
      // facet stays within max_error_m of the surface.
      TessellationConfig half = c;
      half.max_error_m = 0.5 * c.max_error_m;
      const int slices = SidesFor(std::max(p.size.x(), p.size.y()), half);
      const int stacks = std::max(3, SidesFor(p.size.maxCoeff(), half) / 2);
      for (int i = 0; i <= stacks; ++i) {
        const double lat = -M_PI / 2 + M_PI * i / stacks;
        const double r = (i == 0 || i == stacks) ? 0.0 : std::cos(lat);
        rings.push_back({std::sin(lat), r});
      }
      Revolve(rings, slices, p.size, R, p.pos, m);
      break;
    }
  }
}

TriangleMesh TessellateTerrain(const scenes::Terrain& t) {
  TriangleMesh m;
  for (int iy = 0; iy < t.ny; ++iy) {
    for (int ix = 0; ix < t.nx; ++ix) {
      AddVertex({t.x0 + ix * t.dx, t.y0 + iy * t.dy, t.heights[iy * t.nx + ix]}, &m);
    }
  }
  for (int iy = 0; iy + 1 < t.ny; ++iy) {
    for (int ix = 0; ix + 1 < t.nx; ++ix) {
      const std::uint32_t a = iy * t.nx + ix, b = a + 1, c = a + t.nx, d = c + 1;
      AddTriangle(a, b, d, &m);
      AddTriangle(a, d, c, &m);
    }
  }
  FinishMesh(&m);
  return m;
}

void FinishMesh(TriangleMesh* m) {
  if (m->vertices.size() % 3 == 0) m->vertices.push_back(0.0f);  // Embree reads 16 bytes per vertex
}

}  // namespace sylva::sim
