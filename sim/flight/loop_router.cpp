#include "sim/flight/loop_router.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <queue>

#include "sim/world/world.hpp"

namespace sylva::sim {
namespace {

using Eigen::Vector2d;

struct ClearanceGrid {
  double x0, y0, step;
  int nx, ny;
  std::vector<float> clearance;  // distance to the nearest surface at flight height (capped)
  Vector2d Centre(int i, int j) const { return {x0 + (i + 0.5) * step, y0 + (j + 0.5) * step}; }
  bool Inside(int i, int j) const { return i >= 0 && j >= 0 && i < nx && j < ny; }
  float At(int i, int j) const { return clearance[j * nx + i]; }
  std::pair<int, int> CellOf(const Vector2d& p) const {
    return {static_cast<int>(std::floor((p.x() - x0) / step)),
            static_cast<int>(std::floor((p.y() - y0) / step))};
  }
};

ClearanceGrid BuildGrid(const World& w, const LoopConfig& c, double radius, double cap) {
  const auto& f = w.forest();
  const double reach = radius + 8.0;
  const double x_lo = std::max(c.centre.x() - reach, -f.size_x / 2 + 1),
               x_hi = std::min(c.centre.x() + reach, f.size_x / 2 - 1);
  const double y_lo = std::max(c.centre.y() - reach, -f.size_y / 2 + 1),
               y_hi = std::min(c.centre.y() + reach, f.size_y / 2 - 1);
  ClearanceGrid g{x_lo,
                  y_lo,
                  c.grid_m,
                  std::max(1, static_cast<int>((x_hi - x_lo) / c.grid_m)),
                  std::max(1, static_cast<int>((y_hi - y_lo) / c.grid_m)),
                  {}};
  g.clearance.resize(static_cast<std::size_t>(g.nx) * g.ny);
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const Vector2d p = g.Centre(i, j);
      const Eigen::Vector3d q(p.x(), p.y(), w.GroundHeight(p.x(), p.y()) + c.height_m);
      const NearestSurface s = w.rays().Nearest(q, cap);
      g.clearance[j * g.nx + i] = static_cast<float>(s.found ? s.distance : cap);
    }
  }
  return g;
}

// The loop keeps out of a disc around its centre, so that it winds around it.
struct Hole {
  Vector2d centre;
  double radius;
};

bool SegmentFree(const ClearanceGrid& g, const Vector2d& a, const Vector2d& b, double need,
                 const Hole& hole) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.25 * g.step))));
  for (int k = 0; k <= n; ++k) {
    const Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
    const auto [i, j] = g.CellOf(p);
    if (!g.Inside(i, j) || g.At(i, j) < need || (p - hole.centre).norm() < hole.radius)
      return false;
  }
  return true;
}

// The cheapest closed walk that winds once counter-clockwise around the centre: Dijkstra on two
// copies of the grid, where stepping across the ray {centre + t (1, 0), t > 0} upwards moves
// from copy 0 to copy 1 (downwards is forbidden); from the start cell in copy 0 to the same cell
// in copy 1. Cells within 0.3 radius of the centre are off limits (the loop encloses them).
// Steps cost their length, more where clearance is small or far from the radius.
std::vector<std::pair<int, int>> ShortestWindingLoop(const ClearanceGrid& g, const Vector2d& centre,
                                                     double radius, const Hole& hole,
                                                     std::pair<int, int> start, double need,
                                                     double prefer) {
  const int n = g.nx * g.ny;
  std::vector<double> cost(2 * n, 1e18);
  std::vector<int> parent(2 * n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const int s0 = start.second * g.nx + start.first, goal = n + s0;
  cost[s0] = 0;
  open.push({0.0, s0});
  while (!open.empty()) {
    const auto [c0, state] = open.top();
    open.pop();
    if (state == goal) break;
    if (c0 > cost[state]) continue;
    const int layer = state / n, idx = state % n, i = idx % g.nx, j = idx / g.nx;
    const Vector2d a = g.Centre(i, j) - centre;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if ((di == 0 && dj == 0) || !g.Inside(i + di, j + dj)) continue;
        const float clear = g.At(i + di, j + dj);
        if (clear < need) continue;
        const Vector2d b = g.Centre(i + di, j + dj) - centre;
        if (b.norm() < hole.radius) continue;  // the loop must enclose a disc, not circle a point
        int next_layer = layer;
        if (a.x() + b.x() > 0) {
          if (a.y() < 0 && b.y() >= 0) ++next_layer;  // counter-clockwise across the ray
          if (a.y() >= 0 && b.y() < 0) continue;      // clockwise: not allowed
        }
        if (next_layer > 1) continue;
        const double w = 1.0 + 2.0 * std::max(0.0, (prefer - clear) / prefer) +
                         4.0 * std::abs(b.norm() - radius) / radius;
        const int next = next_layer * n + (j + dj) * g.nx + i + di;
        const double nc = c0 + std::hypot(di, dj) * g.step * w;
        if (nc < cost[next]) {
          cost[next] = nc;
          parent[next] = state;
          open.push({nc, next});
        }
      }
    }
  }
  std::vector<std::pair<int, int>> cells;
  if (parent[goal] < 0) return cells;
  for (int st = parent[goal]; st != -1; st = parent[st])
    cells.push_back({(st % n) % g.nx, (st % n) / g.nx});
  std::reverse(cells.begin(), cells.end());  // starts at the start cell, ends next to it
  return cells;
}

std::vector<Vector2d> Route(const ClearanceGrid& g, const LoopConfig& c, double radius,
                            double hole_fraction, double need, double required) {
  // Start on the ray, at the free cell nearest to centre + (radius, 0) with y >= centre.y.
  std::pair<int, int> start{-1, -1};
  double best = 1e18;
  const Vector2d target = c.centre + Vector2d(radius, 0);
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const Vector2d p = g.Centre(i, j);
      if (g.At(i, j) < need || p.y() < c.centre.y() || p.x() <= c.centre.x()) continue;
      const double d = (p - target).norm();
      if (d < best) best = d, start = {i, j};
    }
  }
  if (start.first < 0 || best > 0.5 * radius)
    throw PlanError(
        fmt::format("loop: no free space near ({:.1f}, {:.1f}) at {:.1f} m above ground with "
                    "{:.2f} m clearance",
                    target.x(), target.y(), c.height_m, required));
  const Hole hole{c.centre, hole_fraction * radius};
  const auto walk = ShortestWindingLoop(g, c.centre, radius, hole, start, need, need + 2.0);
  if (walk.size() < 4)
    throw PlanError(fmt::format(
        "loop: no loop around ({:.1f}, {:.1f}) at {:.1f} m above ground with {:.2f} m clearance",
        c.centre.x(), c.centre.y(), c.height_m, required));
  // Line-of-sight shortcuts, no longer than length / waypoints so that the loop keeps its size.
  const double max_jump = 2 * M_PI * radius / c.waypoints;
  std::vector<Vector2d> route;
  std::size_t i = 0;
  while (i < walk.size()) {
    const Vector2d a = g.Centre(walk[i].first, walk[i].second);
    route.push_back(a);
    std::size_t j = i + 1;
    while (j + 1 < walk.size()) {
      const Vector2d b = g.Centre(walk[j + 1].first, walk[j + 1].second);
      if ((b - a).norm() > max_jump || !SegmentFree(g, a, b, need, hole)) break;
      ++j;
    }
    i = j;
  }
  return route;
}

}  // namespace

std::vector<Vector2d> RouteLoop(const World& w, const LoopConfig& c, double required) {
  const double radius = c.length_m / (2 * M_PI);
  const double need = required + 0.75 * c.grid_m;  // a cell centre stands for the whole cell
  const ClearanceGrid g = BuildGrid(w, c, radius, need + 3.0);
  // Prefer a spare margin (so that smoothing the corners keeps the clearance) and a loop that
  // stays out of most of its circle (so that it has about the asked length); relax both in
  // tight stands.
  for (double spare : {0.6, 0.3, 0.0}) {
    for (double hole : {0.7, 0.5, 0.3}) {
      try {
        return Route(g, c, radius, hole, need + spare, required);
      } catch (const PlanError&) {
        if (spare == 0.0 && hole == 0.3) throw;
      }
    }
  }
  throw PlanError("loop: unreachable");
}

}  // namespace sylva::sim
