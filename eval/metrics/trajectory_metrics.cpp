#include "eval/metrics/trajectory_metrics.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "eval/config/config_error.hpp"

namespace sylva::eval {
namespace {

constexpr double kDeg = 180.0 / M_PI;

double AngleDeg(const Eigen::Matrix3d& R) {
  // Rotation angle from the trace, clamped against rounding (evo: arccos((tr - 1) / 2)).
  return std::acos(std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0)) * kDeg;
}

struct Pose {
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
};

// The relative motion from a to b: a^-1 b.
Pose Between(const Pose& a, const Pose& b) {
  return {a.R.transpose() * b.R, a.R.transpose() * (b.p - a.p)};
}

// Yaw-only alignment (rotation about z and translation), least squares in closed form.
void AlignYaw(const Eigen::Matrix3Xd& est, const Eigen::Matrix3Xd& gt, Eigen::Matrix3d* R,
              Eigen::Vector3d* t) {
  const Eigen::Vector3d me = est.rowwise().mean(), mg = gt.rowwise().mean();
  double s = 0, c = 0;
  for (Eigen::Index i = 0; i < est.cols(); ++i) {
    const Eigen::Vector3d e = est.col(i) - me, g = gt.col(i) - mg;
    c += e.x() * g.x() + e.y() * g.y();
    s += e.x() * g.y() - e.y() * g.x();
  }
  *R = Eigen::AngleAxisd(std::atan2(s, c), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  *t = mg - *R * me;
}

}  // namespace

const char* AlignmentName(Alignment a) {
  switch (a) {
    case Alignment::kSe3:
      return "se3";
    case Alignment::kSim3:
      return "sim3";
    case Alignment::kYaw:
      return "yaw";
    case Alignment::kNone:
      return "none";
  }
  return "?";
}

Alignment ParseAlignment(const std::string& name, const std::string& what) {
  for (Alignment a : {Alignment::kSe3, Alignment::kSim3, Alignment::kYaw, Alignment::kNone}) {
    if (name == AlignmentName(a)) return a;
  }
  throw ConfigError(what + ": '" + name + "' is not an alignment (se3, sim3, yaw, none)");
}

ErrorStats Stats(std::vector<double> v) {
  ErrorStats s;
  s.count = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0, sum2 = 0;
  for (double x : v) sum += x, sum2 += x * x;
  const double n = static_cast<double>(v.size());
  s.mean = sum / n;
  s.rmse = std::sqrt(sum2 / n);
  s.std = std::sqrt(std::max(0.0, sum2 / n - s.mean * s.mean));  // population, as numpy's std
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  s.median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  return s;
}

namespace {

// Each estimate pose with the truth pose nearest in time, within max_dt: the pairs.
void Associate(const std::vector<TumPose>& truth, const std::vector<TumPose>& estimate,
               double max_dt_s, std::vector<Pose>* gt, std::vector<Pose>* est) {
  for (const TumPose& e : estimate) {
    const auto it = std::lower_bound(truth.begin(), truth.end(), e.t_s,
                                     [](const TumPose& p, double t) { return p.t_s < t; });
    const TumPose* best = nullptr;
    if (it != truth.end()) best = &*it;
    if (it != truth.begin() &&
        (!best || std::abs(std::prev(it)->t_s - e.t_s) < std::abs(best->t_s - e.t_s)))
      best = &*std::prev(it);
    if (!best || std::abs(best->t_s - e.t_s) > max_dt_s + 1e-9) continue;
    gt->push_back({best->q.normalized().toRotationMatrix(), best->p});
    est->push_back({e.q.normalized().toRotationMatrix(), e.p});
  }
}

// The estimate aligned onto the truth by positions (truth ~ scale R est + t), in place.
void Align(const std::vector<Pose>& gt, Alignment align, std::vector<Pose>* est,
           TrajectoryScore* r) {
  const Eigen::Index n = static_cast<Eigen::Index>(gt.size());
  Eigen::Matrix3Xd P(3, n), Q(3, n);
  for (Eigen::Index i = 0; i < n; ++i) P.col(i) = (*est)[i].p, Q.col(i) = gt[i].p;
  if (align == Alignment::kSe3 || align == Alignment::kSim3) {
    const Eigen::Matrix4d T = Eigen::umeyama(P, Q, align == Alignment::kSim3);
    r->scale = T.block<3, 1>(0, 0).norm();
    r->R_align = T.block<3, 3>(0, 0) / r->scale;
    r->t_align = T.block<3, 1>(0, 3);
  } else if (align == Alignment::kYaw) {
    AlignYaw(P, Q, &r->R_align, &r->t_align);
  }
  for (Pose& e : *est) {
    e.p = r->scale * r->R_align * e.p + r->t_align;
    e.R = r->R_align * e.R;
  }
}

// Relative errors along the truth's path: RPE over non-overlapping segments of each delta, and
// KITTI-style drift over segments of every delta starting at every drift_step-th pose.
void AddRelativeErrors(const std::vector<Pose>& gt, const std::vector<Pose>& est,
                       const ScoreConfig& c, TrajectoryScore* r) {
  const Eigen::Index n = static_cast<Eigen::Index>(gt.size());
  // Path length along the truth, cumulative.
  std::vector<double> path(n, 0.0);
  for (Eigen::Index i = 1; i < n; ++i) path[i] = path[i - 1] + (gt[i].p - gt[i - 1].p).norm();
  r->path_length_m = path.back();
  const auto end_of_segment = [&](Eigen::Index i, double delta) {
    const auto it = std::lower_bound(path.begin() + i, path.end(), path[i] + delta);
    return it == path.end() ? Eigen::Index(-1) : static_cast<Eigen::Index>(it - path.begin());
  };
  const auto relative_error = [&](Eigen::Index i, Eigen::Index j) {
    const Pose dg = Between(gt[i], gt[j]), de = Between(est[i], est[j]);
    return Pose{dg.R.transpose() * de.R, dg.R.transpose() * (de.p - dg.p)};  // dg^-1 de
  };

  // RPE: non-overlapping segments, each ending at the first pose a delta of path further on.
  for (double delta : c.rpe_deltas_m) {
    std::vector<double> t_err, r_err, pct;
    for (Eigen::Index i = 0; i < n;) {
      const Eigen::Index j = end_of_segment(i, delta);
      if (j < 0) break;
      const Pose e = relative_error(i, j);
      t_err.push_back(e.p.norm());
      r_err.push_back(AngleDeg(e.R));
      pct.push_back(100.0 * e.p.norm() / (path[j] - path[i]));
      i = j;
    }
    if (t_err.empty()) continue;
    RpeStats s;
    s.delta_m = delta;
    s.trans_m = Stats(t_err);
    s.rot_deg = Stats(r_err);
    s.trans_pct = Stats(pct).mean;
    r->rpe.push_back(s);
  }

  // KITTI-style drift.
  double pct_sum = 0, deg_sum = 0;
  long segments = 0;
  for (double delta : c.rpe_deltas_m) {
    for (Eigen::Index i = 0; i < n; i += std::max(1, c.drift_step)) {
      const Eigen::Index j = end_of_segment(i, delta);
      if (j < 0) break;
      const Pose e = relative_error(i, j);
      const double len = path[j] - path[i];
      pct_sum += 100.0 * e.p.norm() / len;
      deg_sum += AngleDeg(e.R) / len;
      ++segments;
    }
  }
  if (segments > 0) {
    r->drift_pct = pct_sum / segments;
    r->drift_deg_per_m = deg_sum / segments;
  }
}

}  // namespace

TrajectoryScore ScoreTrajectory(const std::vector<TumPose>& truth,
                                const std::vector<TumPose>& estimate, const ScoreConfig& c) {
  TrajectoryScore r;
  r.estimated = static_cast<int>(estimate.size());
  r.align = c.align;
  std::vector<Pose> gt, est;
  Associate(truth, estimate, c.max_dt_s, &gt, &est);
  r.matched = static_cast<int>(gt.size());
  if (r.matched < 3) {
    throw ConfigError(fmt::format(
        "only {} of {} estimated poses have a ground-truth pose within {} s: nothing to score",
        r.matched, r.estimated, c.max_dt_s));
  }
  Align(gt, c.align, &est, &r);
  // Absolute errors.
  const std::size_t n = gt.size();
  std::vector<double> trans(n), rot(n);
  for (std::size_t i = 0; i < n; ++i) {
    trans[i] = (gt[i].p - est[i].p).norm();
    rot[i] = AngleDeg(gt[i].R.transpose() * est[i].R);
  }
  r.ate_trans_m = Stats(trans);
  r.ate_rot_deg = Stats(rot);
  AddRelativeErrors(gt, est, c, &r);
  return r;
}

std::string FormatScore(const TrajectoryScore& s) {
  std::string out = fmt::format("poses: {} estimated, {} matched; alignment {}", s.estimated,
                                s.matched, AlignmentName(s.align));
  if (s.align == Alignment::kSim3) out += fmt::format(" (scale {:.6f})", s.scale);
  out += fmt::format("; truth path {:.1f} m\n", s.path_length_m);
  const auto row = [](const char* name, const ErrorStats& e, const char* unit) {
    return fmt::format(
        "{:<22} rmse {:9.4f}  mean {:9.4f}  median {:9.4f}  std {:9.4f}  min {:9.4f}  max {:9.4f}  "
        "{} (n={})\n",
        name, e.rmse, e.mean, e.median, e.std, e.min, e.max, unit, e.count);
  };
  out += row("ATE translation", s.ate_trans_m, "m");
  out += row("ATE rotation", s.ate_rot_deg, "deg");
  for (const RpeStats& r : s.rpe) {
    out += row(fmt::format("RPE {:g} m translation", r.delta_m).c_str(), r.trans_m, "m");
    out += row(fmt::format("RPE {:g} m rotation", r.delta_m).c_str(), r.rot_deg, "deg");
  }
  out += fmt::format("drift (KITTI-style)    {:.4f} %  {:.6f} deg/m\n", s.drift_pct,
                     s.drift_deg_per_m);
  return out;
}

std::string ScoreJson(const TrajectoryScore& s) {
  const auto stats = [](const ErrorStats& e) {
    return nlohmann::json{{"count", e.count},   {"rmse", e.rmse}, {"mean", e.mean},
                          {"median", e.median}, {"std", e.std},   {"min", e.min},
                          {"max", e.max}};
  };
  nlohmann::json j{{"estimated", s.estimated},
                   {"matched", s.matched},
                   {"alignment", AlignmentName(s.align)},
                   {"scale", s.scale},
                   {"path_length_m", s.path_length_m},
                   {"ate_trans_m", stats(s.ate_trans_m)},
                   {"ate_rot_deg", stats(s.ate_rot_deg)},
                   {"drift_pct", s.drift_pct},
                   {"drift_deg_per_m", s.drift_deg_per_m}};
  j["rpe"] = nlohmann::json::array();
  for (const RpeStats& r : s.rpe) {
    j["rpe"].push_back({{"delta_m", r.delta_m},
                        {"trans_m", stats(r.trans_m)},
                        {"rot_deg", stats(r.rot_deg)},
                        {"trans_pct", r.trans_pct}});
  }
  return j.dump(2) + "\n";
}

}  // namespace sylva::eval
