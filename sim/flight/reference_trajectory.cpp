#include "sim/flight/reference_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sylva::sim {
namespace {

using Eigen::Vector3d;
constexpr double kDs = 0.1;  // path resampling step (m)

std::vector<Vector3d> Densify(const Path& path) {
  std::vector<Vector3d> pts = path.points;
  if (path.closed) pts.push_back(path.points.front());
  std::vector<Vector3d> out{pts.front()};
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const Vector3d d = pts[i] - pts[i - 1];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / kDs)));
    for (int k = 1; k <= n; ++k) out.push_back(pts[i - 1] + d * (static_cast<double>(k) / n));
  }
  return out;
}

// Moving average of half-width w, three passes (close to a Gaussian); ends are pinned on open
// paths and wrap around on closed ones.
std::vector<Vector3d> SmoothPath(const std::vector<Vector3d>& in, int w, bool closed) {
  std::vector<Vector3d> a = in, b(in.size());
  const int n = static_cast<int>(in.size());
  const int m = closed ? n - 1 : n;  // closed: last point duplicates the first
  for (int pass = 0; pass < 3; ++pass) {
    for (int i = 0; i < m; ++i) {
      Vector3d sum = Vector3d::Zero();
      int count = 0;
      const int reach = closed ? w : std::min({w, i, m - 1 - i});
      for (int k = -reach; k <= reach; ++k) {
        sum += a[closed ? ((i + k) % m + m) % m : i + k];
        ++count;
      }
      b[i] = sum / count;
    }
    if (closed) b[n - 1] = b[0];
    std::swap(a, b);
  }
  return a;
}

// Gaussian smoothing of a time series (sigma in samples), ends held.
template <typename T>
std::vector<T> SmoothSeries(const std::vector<T>& in, double sigma) {
  const int half = static_cast<int>(std::ceil(3 * sigma));
  std::vector<double> kernel(2 * half + 1);
  double total = 0;
  for (int k = -half; k <= half; ++k)
    total += kernel[k + half] = std::exp(-0.5 * k * k / (sigma * sigma));
  const int n = static_cast<int>(in.size());
  std::vector<T> out(in.size());
  for (int i = 0; i < n; ++i) {
    T sum = in[i] * 0.0;
    for (int k = -half; k <= half; ++k)
      sum += in[std::clamp(i + k, 0, n - 1)] * (kernel[k + half] / total);
    out[i] = sum;
  }
  return out;
}

std::vector<double> SpeedProfile(const std::vector<Vector3d>& p, const std::vector<double>& s,
                                 const ProfileConfig& c) {
  const int n = static_cast<int>(p.size());
  std::vector<double> v(n, c.speed_mps);
  const int k = 5;  // curvature from points +-0.5 m apart
  for (int i = k; i + k < n; ++i) {
    const Vector3d a = p[i - k], b = p[i], d = p[i + k];
    const double ab = (b - a).norm(), bd = (d - b).norm(), ad = (d - a).norm();
    const double area2 = (b - a).cross(d - a).norm();
    if (ab * bd * ad > 1e-12) {
      const double kappa = 2 * area2 / (ab * bd * ad);
      if (kappa > 1e-9) v[i] = std::min(v[i], std::sqrt(c.max_lateral_accel_mps2 / kappa));
    }
  }
  v.front() = v.back() = 0;
  for (int i = 1; i < n; ++i)
    v[i] =
        std::min(v[i], std::sqrt(v[i - 1] * v[i - 1] + 2 * c.max_accel_mps2 * (s[i] - s[i - 1])));
  for (int i = n - 2; i >= 0; --i)
    v[i] =
        std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2 * c.max_accel_mps2 * (s[i + 1] - s[i])));
  return v;
}

}  // namespace

ReferenceTrajectory::ReferenceTrajectory(const Path& path, const ProfileConfig& c) {
  if (path.points.size() < 2)
    throw std::invalid_argument("a flight path needs at least two points");
  std::vector<Vector3d> p = Densify(path);
  p = SmoothPath(p, std::max(1, static_cast<int>(c.corner_radius_m / kDs / 2)), path.closed);
  std::vector<double> s(p.size(), 0.0);
  for (std::size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
  length_m_ = s.back();
  if (length_m_ < 0.5) throw std::invalid_argument("a flight path must be at least 0.5 m long");
  const std::vector<double> v = SpeedProfile(p, s, c);

  // Time along the path, then positions on a uniform time grid (with the hovers).
  std::vector<double> t(p.size(), 0.0);
  for (std::size_t i = 1; i < p.size(); ++i)
    t[i] = t[i - 1] + 2 * (s[i] - s[i - 1]) / std::max(v[i] + v[i - 1], 1e-3);
  std::vector<Vector3d> pos;
  const int hover = static_cast<int>(std::lround(c.hover_s / kDt));
  for (int i = 0; i < hover; ++i) pos.push_back(p.front());
  std::size_t j = 0;
  for (double tt = 0; tt < t.back(); tt += kDt) {
    while (j + 2 < t.size() && t[j + 1] < tt) ++j;
    const double f = std::clamp((tt - t[j]) / std::max(t[j + 1] - t[j], 1e-9), 0.0, 1.0);
    pos.push_back(p[j] + f * (p[j + 1] - p[j]));
  }
  for (int i = 0; i <= hover; ++i) pos.push_back(p.back());
  pos = SmoothSeries(pos, 0.15 / kDt);

  const int n = static_cast<int>(pos.size());
  samples_.resize(n);
  for (int i = 0; i < n; ++i) {
    const int a = std::max(i - 1, 0), b = std::min(i + 1, n - 1);
    samples_[i].t_s = i * kDt;
    samples_[i].p = pos[i];
    samples_[i].v = (pos[b] - pos[a]) / ((b - a) * kDt);
  }
  for (int i = 0; i < n; ++i) {
    const int a = std::max(i - 1, 0), b = std::min(i + 1, n - 1);
    samples_[i].a = (samples_[b].v - samples_[a].v) / ((b - a) * kDt);
  }
  // Heading follows the horizontal velocity; held while hovering.
  std::vector<double> yaw(n);
  double last = 0;
  bool found = false;
  for (int i = 0; i < n && !found; ++i) {
    if (samples_[i].v.head<2>().norm() > 0.05)
      last = std::atan2(samples_[i].v.y(), samples_[i].v.x()), found = true;
  }
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d vxy = samples_[i].v.head<2>();
    if (vxy.norm() > 0.2) {
      double y = std::atan2(vxy.y(), vxy.x());
      while (y - last > M_PI) y -= 2 * M_PI;
      while (y - last < -M_PI) y += 2 * M_PI;
      last = y;
    }
    yaw[i] = last;
  }
  yaw = SmoothSeries(yaw, 0.5 / kDt);
  for (int i = 0; i < n; ++i) {
    const int a = std::max(i - 1, 0), b = std::min(i + 1, n - 1);
    samples_[i].yaw = yaw[i];
    samples_[i].yaw_rate = (yaw[b] - yaw[a]) / ((b - a) * kDt);
  }
}

ReferenceSample ReferenceTrajectory::Sample(double t_s) const {
  if (samples_.empty()) return {};
  const double f = std::clamp(t_s / kDt, 0.0, static_cast<double>(samples_.size() - 1));
  const std::size_t i = std::min(static_cast<std::size_t>(f), samples_.size() - 2);
  const double w = f - i;
  const ReferenceSample& a = samples_[i];
  const ReferenceSample& b = samples_[i + 1];
  ReferenceSample r;
  r.t_s = t_s;
  r.p = a.p + w * (b.p - a.p);
  r.v = a.v + w * (b.v - a.v);
  r.a = a.a + w * (b.a - a.a);
  r.yaw = a.yaw + w * (b.yaw - a.yaw);
  r.yaw_rate = a.yaw_rate + w * (b.yaw_rate - a.yaw_rate);
  return r;
}

}  // namespace sylva::sim
