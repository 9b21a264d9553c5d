#include "sim/world/terrain_tiles.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace sylva::sim {

std::map<std::pair<long, long>, TerrainTileCells> TerrainTiles(const scenes::Terrain& t,
                                                               double tile_m) {
  std::map<std::pair<long, long>, TerrainTileCells> tiles;
  for (int iy = 0; iy + 1 < t.ny; ++iy) {
    for (int ix = 0; ix + 1 < t.nx; ++ix) {
      const double cx = t.x0 + (ix + 0.5) * t.dx, cy = t.y0 + (iy + 0.5) * t.dy;
      TerrainTileCells& c = tiles[{static_cast<long>(std::floor(cx / tile_m)),
                                   static_cast<long>(std::floor(cy / tile_m))}];
      c.x_lo = std::min(c.x_lo, ix), c.x_hi = std::max(c.x_hi, ix + 1);
      c.y_lo = std::min(c.y_lo, iy), c.y_hi = std::max(c.y_hi, iy + 1);
    }
  }
  return tiles;
}

TerrainTileMesh TessellateTerrainTile(const scenes::Terrain& t, const TerrainTileCells& c) {
  TerrainTileMesh tile;
  TriangleMesh* mesh = &tile.mesh;
  std::vector<float>* normals = &tile.normals;
  const auto height = [&](int ix, int iy) {
    return t.heights[static_cast<std::size_t>(iy) * t.nx + ix];
  };
  const auto normal = [&](int ix, int iy) { return t.Normal(t.x0 + ix * t.dx, t.y0 + iy * t.dy); };
  const auto add = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
    mesh->vertices.insert(
        mesh->vertices.end(),
        {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
    normals->insert(normals->end(), {static_cast<float>(n.x()), static_cast<float>(n.y()),
                                     static_cast<float>(n.z())});
    return static_cast<std::uint32_t>(mesh->num_vertices() - 1);
  };
  const auto point = [&](int ix, int iy, double z) {
    return Eigen::Vector3d(t.x0 + ix * t.dx, t.y0 + iy * t.dy, z);
  };
  const int w = c.x_hi - c.x_lo + 1;  // vertices per row
  double base = std::numeric_limits<double>::infinity();
  for (int iy = c.y_lo; iy <= c.y_hi; ++iy) {
    for (int ix = c.x_lo; ix <= c.x_hi; ++ix) {
      add(point(ix, iy, height(ix, iy)), normal(ix, iy));
      base = std::min(base, height(ix, iy));
    }
  }
  base -= 1.0;
  for (int iy = c.y_lo; iy < c.y_hi; ++iy) {
    for (int ix = c.x_lo; ix < c.x_hi; ++ix) {
      const auto a = static_cast<std::uint32_t>((iy - c.y_lo) * w + (ix - c.x_lo)), b = a + 1,
                 cc = a + w, d = cc + 1;
      mesh->indices.insert(mesh->indices.end(), {a, b, d, a, d, cc});
    }
  }
  // Walls, side by side counter-clockwise seen from above (each seen from outside: counter-
  // clockwise too), each a fan from its first bottom corner.
  const std::array<std::pair<Eigen::Vector2i, Eigen::Vector2i>, 4> sides = {
      {{{c.x_lo, c.y_lo}, {1, 0}},
       {{c.x_hi, c.y_lo}, {0, 1}},
       {{c.x_hi, c.y_hi}, {-1, 0}},
       {{c.x_lo, c.y_hi}, {0, -1}}}};
  for (const auto& [from, step] : sides) {
    const int n = step.x() != 0 ? c.x_hi - c.x_lo : c.y_hi - c.y_lo;
    const Eigen::Vector3d out(step.y(), -step.x(), 0);  // outward: the step turned clockwise
    std::vector<std::uint32_t> top;
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector2i g = from + i * step;
      top.push_back(add(point(g.x(), g.y(), height(g.x(), g.y())), out));
    }
    const Eigen::Vector2i end = from + n * step;
    const std::uint32_t b0 = add(point(from.x(), from.y(), base), out),
                        bn = add(point(end.x(), end.y(), base), out);
    mesh->indices.insert(mesh->indices.end(), {b0, bn, top[n]});
    for (int i = n; i > 0; --i) mesh->indices.insert(mesh->indices.end(), {b0, top[i], top[i - 1]});
  }
  const Eigen::Vector3d down(0, 0, -1);
  const std::uint32_t b00 = add(point(c.x_lo, c.y_lo, base), down),
                      b10 = add(point(c.x_hi, c.y_lo, base), down),
                      b11 = add(point(c.x_hi, c.y_hi, base), down),
                      b01 = add(point(c.x_lo, c.y_hi, base), down);
  mesh->indices.insert(mesh->indices.end(), {b00, b11, b10, b00, b01, b11});
  return tile;
}

}  // namespace sylva::sim
