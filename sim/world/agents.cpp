#include "sim/world/agents.hpp"

#include <cmath>

#include "random/rng.hpp"

namespace sylva::sim {
namespace {

// Position on [-half, half] of a point moving from x0 at velocity v, reflecting at the ends.
double Bounce(double x0, double v, double t, double half) {
  const double span = 2 * half;
  double u = std::fmod(x0 + half + v * t, 2 * span);
  if (u < 0) u += 2 * span;
  return (u <= span ? u : 2 * span - u) - half;
}

// Ray against a vertical capsule (segment a..b of radius r): the nearest t in [0, t_max].
std::optional<std::pair<double, Eigen::Vector3d>> RayCapsule(const Eigen::Vector3d& o,
                                                             const Eigen::Vector3d& d,
                                                             const Eigen::Vector3d& a,
                                                             const Eigen::Vector3d& b, double r,
                                                             double t_max) {
  // Closest approach of the ray to the segment's axis, then a sphere test around that point.
  const Eigen::Vector3d ab = b - a, ao = o - a;
  const double len = ab.norm();
  const Eigen::Vector3d u = ab / len;
  // Infinite cylinder part.
  const Eigen::Vector3d dp = d - d.dot(u) * u, op = ao - ao.dot(u) * u;
  const double A = dp.squaredNorm(), B = 2 * dp.dot(op), C = op.squaredNorm() - r * r;
  std::optional<std::pair<double, Eigen::Vector3d>> best;
  auto consider = [&](double t, const Eigen::Vector3d& n) {
    if (t >= 0 && t <= t_max && (!best || t < best->first)) best = {{t, n}};
  };
  if (A > 1e-12) {
    const double disc = B * B - 4 * A * C;
    if (disc >= 0) {
      const double t = (-B - std::sqrt(disc)) / (2 * A);
      const double s = (ao + t * d).dot(u);
      if (s >= 0 && s <= len) {
        const Eigen::Vector3d p = o + t * d;
        consider(t, (p - (a + s * u)).normalized());
      }
    }
  }
  for (const Eigen::Vector3d& c : {a, b}) {  // the two hemispherical caps
    const Eigen::Vector3d oc = o - c;
    const double bq = oc.dot(d), cq = oc.squaredNorm() - r * r, disc = bq * bq - cq;
    if (disc >= 0) {
      const double t = -bq - std::sqrt(disc);
      consider(t, (o + t * d - c).normalized());
    }
  }
  return best;
}

}  // namespace

AgentSet::AgentSet(const scenes::Forest& forest, int count, double speed, double start_s,
                   double end_s, std::uint64_t seed, double radius, double height,
                   std::uint32_t first_id)
    : terrain_(forest.terrain),
      half_x_(forest.size_x / 2 - 1),
      half_y_(forest.size_y / 2 - 1),
      speed_(speed),
      start_s_(start_s),
      end_s_(end_s),
      radius_(radius),
      height_(height),
      first_id_(first_id) {
  random::Rng rng(seed, "sim.agents");
  for (int k = 0; k < count; ++k) {
    start_.push_back({rng.Uniform(-half_x_, half_x_), rng.Uniform(-half_y_, half_y_)});
    const double h = rng.Uniform(0, 2 * M_PI);
    heading_.push_back({std::cos(h), std::sin(h)});
  }
}

bool AgentSet::Present(msgs::TimeNs t_ns) const {
  const double t = msgs::NsToSeconds(t_ns);
  return t >= start_s_ && t < end_s_;
}

Eigen::Vector3d AgentSet::Position(int k, msgs::TimeNs t_ns) const {
  const double t = msgs::NsToSeconds(t_ns) - start_s_;
  const double x = Bounce(start_[k].x(), speed_ * heading_[k].x(), t, half_x_);
  const double y = Bounce(start_[k].y(), speed_ * heading_[k].y(), t, half_y_);
  return {x, y, terrain_.Height(x, y)};
}

std::optional<AgentHit> AgentSet::Intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                            double t_max, msgs::TimeNs t_ns) const {
  if (!Present(t_ns)) return std::nullopt;
  std::optional<AgentHit> best;
  for (int k = 0; k < size(); ++k) {
    const Eigen::Vector3d foot = Position(k, t_ns);
    const Eigen::Vector3d a = foot + Eigen::Vector3d(0, 0, radius_),
                          b = foot + Eigen::Vector3d(0, 0, height_ - radius_);
    // Cheap reject: the ray's distance to the agent's centre.
    const Eigen::Vector3d mid = 0.5 * (a + b), om = mid - o;
    const double along = om.dot(d);
    if (along < -height_ || along > t_max + height_ ||
        (om - along * d).norm() > 0.5 * height_ + radius_)
      continue;
    if (auto h = RayCapsule(o, d, a, b, radius_, t_max);
        h && (!best || h->first < best->distance)) {
      best =
          AgentHit{h->first, h->second.dot(d) > 0 ? Eigen::Vector3d(-h->second) : h->second, id(k)};
    }
  }
  return best;
}

}  // namespace sylva::sim
