#include "sim/perturb/apply.hpp"

#include <algorithm>
#include <cmath>

#include "random/rng.hpp"

namespace sylva::sim {
namespace {

// Head azimuth of a point in the sensor frame, clockwise from forward, in [0, 360).
double Azimuth(const msgs::LidarPoint& p) {
  const double a = std::atan2(-p.y, p.x) * 180.0 / M_PI;
  return a < 0 ? a + 360.0 : a;
}

bool InSector(double a, const std::array<double, 2>& s) {
  const double from = std::fmod(std::fmod(s[0], 360.0) + 360.0, 360.0),
               to = std::fmod(std::fmod(s[1], 360.0) + 360.0, 360.0);
  return from <= to ? (a >= from && a <= to) : (a >= from || a <= to);
}

// fn(perturbation index, its kind, its first agent id) for every dynamic_agents perturbation: each
// its own run of ids from kAgentIdBase, in the perturbations' order, whatever sensors it targets.
template <class Fn>
void ForEachAgentPerturbation(const std::vector<Perturbation>& ps, Fn fn) {
  std::uint32_t first_id = kAgentIdBase;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const auto* a = ps[i].As<perturb::DynamicAgents>();
    if (!a) continue;
    fn(i, *a, first_id);
    first_id += static_cast<std::uint32_t>(std::max(a->count, 0));
  }
}

}  // namespace

void PerturbLidar(const std::vector<Perturbation>& ps, const LidarConfig& lidar, std::uint64_t seed,
                  int scan_index, LidarFrame* f, bool* dropped, PerturbationStats* stats) {
  *dropped = false;
  if (Silenced(ps, "lidar", f->true_stamp_ns)) {
    stats->lidar_points_removed += static_cast<long>(f->scan.points.size());
    f->scan.points.clear();
    f->truth.clear();
    *dropped = true;
    ++stats->lidar_scans_dropped;
    return;
  }
  random::Rng rng(seed, "sim.perturb.lidar." + std::to_string(scan_index));
  for (const Perturbation& p : ps) {
    // Only these change points (a dropout silences the scan above; clock and agents act elsewhere).
    const auto* noise = p.As<perturb::Noise>();
    const auto* occlusion = p.As<perturb::Occlusion>();
    const auto* outliers = p.As<perturb::Outliers>();
    if (!(noise || occlusion || outliers) || !p.Targets("lidar")) continue;
    std::vector<msgs::LidarPoint> points;
    std::vector<LidarPointTruth> truth;
    points.reserve(f->scan.points.size());
    truth.reserve(f->truth.size());
    for (std::size_t i = 0; i < f->scan.points.size(); ++i) {
      msgs::LidarPoint pt = f->scan.points[i];
      const LidarPointTruth tr = f->truth[i];
      const msgs::TimeNs t = f->true_stamp_ns + msgs::SecondsToNs(pt.time_offset_s);
      if (!p.Active(t)) {
        points.push_back(pt), truth.push_back(tr);
        continue;
      }
      const double r = std::sqrt(pt.x * pt.x + pt.y * pt.y + pt.z * pt.z);
      if (noise) {
        // Scaling sigma by s adds independent noise of sqrt(s^2 - 1) sigma (or none when s <= 1).
        const double extra = RangeNoiseSigma(
            std::sqrt(std::max(noise->scale * noise->scale - 1.0, 0.0)) * lidar.range_sigma_m,
            noise->range_noise_pct, r);
        const double k = std::max(0.0, r + rng.Normal(0, extra)) / std::max(r, 1e-9);
        pt.x = static_cast<float>(pt.x * k), pt.y = static_cast<float>(pt.y * k),
        pt.z = static_cast<float>(pt.z * k);
      } else if (occlusion && InSector(Azimuth(pt), occlusion->azimuth_deg)) {
        if (occlusion->body_m < lidar.min_range_m) {  // a mask, or a body too close to return from
          ++stats->lidar_points_removed;
          continue;
        }
        // The beam stops at the body: a return at its distance, weak (bark, cloth, a hand).
        const double k = occlusion->body_m / std::max(r, 1e-9);
        pt.x = static_cast<float>(pt.x * k), pt.y = static_cast<float>(pt.y * k),
        pt.z = static_cast<float>(pt.z * k);
        pt.intensity = 20;
        points.push_back(pt);
        truth.push_back({kOccluderId, scenes::SemanticClass::kOther,
                         static_cast<float>(occlusion->body_m), tr.return_kind});
        ++stats->lidar_points_occluded;
        continue;
      }
      points.push_back(pt), truth.push_back(tr);
      if (outliers && rng.Bernoulli(outliers->ratio)) {
        // A spurious return on the same beam at a random range (dust, insects, crosstalk).
        msgs::LidarPoint o = pt;
        const double ro = rng.Uniform(lidar.min_range_m, std::min(lidar.max_range_m, 2 * r + 1));
        const double k = ro / std::max(r, 1e-9);
        o.x = static_cast<float>(pt.x * k), o.y = static_cast<float>(pt.y * k),
        o.z = static_cast<float>(pt.z * k);
        o.intensity = static_cast<float>(rng.UniformInt(0, 40));
        points.push_back(o);
        truth.push_back(
            {kOutlierId, scenes::SemanticClass::kOther, static_cast<float>(ro), tr.return_kind});
        ++stats->lidar_outliers_added;
      }
    }
    f->scan.points.swap(points);
    f->truth.swap(truth);
  }
}

void PerturbImu(const std::vector<Perturbation>& ps, const ImuConfig& imu, std::uint64_t seed,
                ImuRecord* rec, PerturbationStats* stats) {
  random::Rng rng(seed, "sim.perturb.imu");
  const double dt = 1.0 / imu.rate_hz;
  const double wa = imu.accel.noise_density / std::sqrt(dt),
               wg = imu.gyro.noise_density / std::sqrt(dt);
  ImuRecord out;
  out.saturated = rec->saturated;
  for (std::size_t i = 0; i < rec->samples.size(); ++i) {
    msgs::ImuSample m = rec->samples[i];
    const msgs::TimeNs t = rec->truth[i].t_ns;
    if (Silenced(ps, "imu", t)) {
      ++stats->imu_samples_dropped;
      continue;
    }
    const double s = NoiseScale(ps, "imu", t);
    if (s > 1.0) {
      const double k = std::sqrt(s * s - 1.0);
      for (int a = 0; a < 3; ++a) {
        m.accel_mps2[a] += rng.Normal(0, k * wa);
        m.gyro_radps[a] += rng.Normal(0, k * wg);
      }
    }
    out.samples.push_back(m);
    out.truth.push_back(rec->truth[i]);
  }
  *rec = std::move(out);
}

GnssConditionsAt GnssConditionsOf(const std::vector<Perturbation>& ps) {
  return [ps](msgs::TimeNs t) {
    GnssConditions c;
    c.silent = Silenced(ps, "gnss", t);
    for (const auto& p : ps) {
      if (p.As<perturb::GnssDenial>() && p.Targets("gnss") && p.Active(t)) c.denied = true;
    }
    c.noise_scale = NoiseScale(ps, "gnss", t);
    return c;
  };
}

void OccludeImage(const std::vector<Perturbation>& ps, const std::string& camera, msgs::TimeNs t,
                  const msgs::CameraIntrinsics& k, CameraFrame* f) {
  for (const auto& p : ps) {
    const auto* o = p.As<perturb::Occlusion>();
    if (!o || !p.Targets(camera) || !p.Active(t)) continue;
    // The sector by column: a pixel's azimuth, clockwise from the optical axis (image right).
    const bool truth = !f->instance.empty();
    for (int x = 0; x < f->width; ++x) {
      double a = std::atan2(x + 0.5 - k.cx, k.fx) * 180.0 / M_PI;
      if (a < 0) a += 360.0;
      if (!InSector(a, o->azimuth_deg)) continue;
      for (int y = 0; y < f->height; ++y) {
        const std::size_t i = static_cast<std::size_t>(y) * f->width + x;
        // A body this close is far out of focus: a flat dark brown, shaded down the image.
        const double shade =
            o->body_m > 0 ? 0.6 + 0.4 * (1.0 - static_cast<double>(y) / f->height) : 0.0;
        const std::uint8_t rgb[3] = {static_cast<std::uint8_t>(40 * shade),
                                     static_cast<std::uint8_t>(30 * shade),
                                     static_cast<std::uint8_t>(22 * shade)};
        std::copy(rgb, rgb + 3, &f->rgb[3 * i]);
        if (truth) {
          f->instance[i] = kOccluderId;
          f->depth_m[i] = static_cast<float>(o->body_m);
          f->material[i] = -1;
        }
      }
    }
  }
}

void BlurImage(const std::vector<Perturbation>& ps, const std::string& camera, msgs::TimeNs t,
               int w, int h, std::vector<std::uint8_t>* rgb) {
  for (const auto& p : ps) {
    const auto* b = p.As<perturb::Blur>();
    if (!b || !p.Targets(camera) || !p.Active(t) || b->blur_px < 2) continue;
    // Box filter along rows (the camera moving sideways during the exposure), clamped at the edges.
    std::vector<std::uint8_t> out(rgb->size());
    const int half = b->blur_px / 2;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        for (int ch = 0; ch < 3; ++ch) {
          int sum = 0;
          for (int k = -half; k <= half; ++k)
            sum += (*rgb)[3 * (static_cast<std::size_t>(y) * w + std::clamp(x + k, 0, w - 1)) + ch];
          out[3 * (static_cast<std::size_t>(y) * w + x) + ch] =
              static_cast<std::uint8_t>((sum + half) / (2 * half + 1));
        }
      }
    }
    rgb->swap(out);
  }
}

std::vector<AgentSet> MakeAgents(const std::vector<Perturbation>& ps, const scenes::Forest& forest,
                                 std::uint64_t seed, const std::string& sensor) {
  std::vector<AgentSet> sets;
  ForEachAgentPerturbation(
      ps, [&](std::size_t i, const perturb::DynamicAgents& a, std::uint32_t first_id) {
        const Perturbation& p = ps[i];
        if (p.Targets(sensor))
          sets.emplace_back(forest, a.count, a.speed_mps, p.start_s, p.end_s, seed + i, 0.25, 1.7,
                            first_id);
      });
  return sets;
}

std::vector<std::uint32_t> AgentIds(const std::vector<Perturbation>& ps) {
  std::vector<std::uint32_t> ids;
  ForEachAgentPerturbation(
      ps, [&](std::size_t, const perturb::DynamicAgents& a, std::uint32_t first_id) {
        for (int k = 0; k < a.count; ++k) ids.push_back(first_id + static_cast<std::uint32_t>(k));
      });
  return ids;
}

}  // namespace sylva::sim
