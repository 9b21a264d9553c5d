#include "sim/loop_router.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <queue>

#include "sim/flight_plan.hpp"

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
    return {static_cast<int>(std::floor((p.x() - x0) / step)), static_cast<int>(std::floor((p.y() - y0) / step))};
  }
};

ClearanceGrid BuildGrid(const World& w, const LoopConfig& c, double radius, double cap) {
  const auto& f = w.forest();
  const double reach = radius + 8.0;
  const double x_lo = std::max(c.centre.x() - reach, -f.size_x / 2 + 1), x_hi = std::min(c.centre.x() + reach, f.size_x / 2 - 1);
  const double y_lo = std::max(c.centre.y() - reach, -f.size_y / 2 + 1), y_hi = std::min(c.centre.y() + reach, f.size_y / 2 - 1);
  ClearanceGrid g{x_lo, y_lo, c.grid_m, std::max(1, static_cast<int>((x_hi - x_lo) / c.grid_m)),
                  std::max(1, static_cast<int>((y_hi - y_lo) / c.grid_m)), {}};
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

std::pair<int, int> Snap(const ClearanceGrid& g, const Vector2d& target, double need) {
  std::pair<int, int> best{-1, -1};
  double best_score = 1e18;
  const auto [ci, cj] = g.CellOf(target);
  const int reach = static_cast<int>(std::ceil(5.0 / g.step));
  for (int j = cj - reach; j <= cj + reach; ++j) {
    for (int i = ci - reach; i <= ci + reach; ++i) {
      if (!g.Inside(i, j) || g.At(i, j) < need) continue;
      const double score = (g.Centre(i, j) - target).norm() - 0.5 * g.At(i, j);
      if (score < best_score) best_score = score, best = {i, j};
    }
  }
  return best;
}

std::vector<std::pair<int, int>> AStar(const ClearanceGrid& g, std::pair<int, int> from, std::pair<int, int> to,
                                       double need, double prefer) {
  const int n = g.nx * g.ny;
  std::vector<double> cost(n, 1e18);
  std::vector<int> parent(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const int start = from.second * g.nx + from.first, goal = to.second * g.nx + to.first;
  auto h = [&](int idx) { return std::hypot(idx % g.nx - to.first, idx / g.nx - to.second) * g.step; };
  cost[start] = 0;
  open.push({h(start), start});
  while (!open.empty()) {
    const auto [f, idx] = open.top();
    open.pop();
    if (idx == goal) break;
    if (f - h(idx) > cost[idx] + 1e-9) continue;
    const int i = idx % g.nx, j = idx / g.nx;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if ((di == 0 && dj == 0) || !g.Inside(i + di, j + dj)) continue;
        const float c = g.At(i + di, j + dj);
        if (c < need) continue;
        const double step = std::hypot(di, dj) * g.step * (1.0 + 2.0 * std::max(0.0, (prefer - c) / prefer));
        const int nidx = (j + dj) * g.nx + i + di;
        if (cost[idx] + step < cost[nidx]) {
          cost[nidx] = cost[idx] + step;
          parent[nidx] = idx;
          open.push({cost[nidx] + h(nidx), nidx});
        }
      }
    }
  }
  std::vector<std::pair<int, int>> cells;
  if (parent[goal] < 0 && goal != start) return cells;
  for (int idx = goal; idx != -1; idx = parent[idx]) cells.push_back({idx % g.nx, idx / g.nx});
  std::reverse(cells.begin(), cells.end());
  return cells;
}

bool SegmentFree(const ClearanceGrid& g, const Vector2d& a, const Vector2d& b, double need) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.25 * g.step))));
  for (int k = 0; k <= n; ++k) {
    const auto [i, j] = g.CellOf(a + (b - a) * (static_cast<double>(k) / n));
    if (!g.Inside(i, j) || g.At(i, j) < need) return false;
  }
  return true;
}

}  // namespace

namespace {

std::vector<Vector2d> Route(const ClearanceGrid& g, const LoopConfig& c, double radius, double need, double required) {
  std::vector<std::pair<int, int>> anchors;
  for (int k = 0; k < c.waypoints; ++k) {
    const double th = 2 * M_PI * k / c.waypoints;
    const Vector2d target = c.centre + radius * Vector2d(std::cos(th), std::sin(th));
    const auto cell = Snap(g, target, need);
    if (cell.first < 0)
      throw PlanError(fmt::format("loop: no free space within 5 m of ({:.1f}, {:.1f}) at {:.1f} m above ground "
                                  "with {:.2f} m clearance", target.x(), target.y(), c.height_m, required));
    anchors.push_back(cell);
  }
  std::vector<Vector2d> route;
  for (int k = 0; k < c.waypoints; ++k) {
    const auto from = anchors[k], to = anchors[(k + 1) % c.waypoints];
    const auto cells = AStar(g, from, to, need, need + 2.0);
    if (cells.empty()) {
      const Vector2d a = g.Centre(from.first, from.second), b = g.Centre(to.first, to.second);
      throw PlanError(fmt::format("loop: no route from ({:.1f}, {:.1f}) to ({:.1f}, {:.1f}) at {:.1f} m above ground "
                                  "with {:.2f} m clearance", a.x(), a.y(), b.x(), b.y(), c.height_m, required));
    }
    for (std::size_t i = 0; i + 1 < cells.size(); ++i) route.push_back(g.Centre(cells[i].first, cells[i].second));
  }
  // Line-of-sight shortcuts around the loop.
  std::vector<Vector2d> simple{route.front()};
  std::size_t i = 0;
  while (i < route.size()) {
    std::size_t j = i + 1;
    while (j + 1 <= route.size() && SegmentFree(g, route[i], route[j % route.size()], need)) ++j;
    const std::size_t next = std::max(i + 1, j - 1);
    if (next >= route.size()) break;
    simple.push_back(route[next]);
    i = next;
  }
  return simple;
}

}  // namespace

std::vector<Vector2d> RouteLoop(const World& w, const LoopConfig& c, double required) {
  const double radius = c.length_m / (2 * M_PI);
  const double need = required + 0.75 * c.grid_m;  // a cell centre stands for the whole cell
  const ClearanceGrid g = BuildGrid(w, c, radius, need + 3.0);
  // Route with a spare margin first, so that smoothing the corners later keeps the clearance;
  // fall back to the bare requirement in tight stands.
  for (double spare : {0.6, 0.3}) {
    try {
      return Route(g, c, radius, need + spare, required);
    } catch (const PlanError&) {
    }
  }
  return Route(g, c, radius, need, required);
}

}  // namespace sylva::sim
