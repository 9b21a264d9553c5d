#include "eval/drive/fly.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "scenes/generator.hpp"
#include "scenes/scene_file.hpp"

namespace sylva::eval {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

scenes::Forest MakeForest(const Scenario& s) {
  if (!s.scene.file.empty()) return scenes::LoadScene(s.scene.file);
  return scenes::GenerateForest(s.scene.params, s.scene.size_m[0], s.scene.size_m[1], s.seed);
}

sim::WorldConfig WorldConfigFor(const Scenario& s, bool render_model) {
  sim::WorldConfig wc;
  wc.uav = s.uav;
  wc.payload_pitch_deg = s.payload.mount_pitch_deg;
  wc.build_render_model = render_model;
  return wc;
}

sim::FlightConfig FlightConfigFor(const Scenario& s) {
  sim::FlightConfig fc;
  fc.gains = s.controller;
  fc.max_duration_s = s.duration_s;
  return fc;
}

int GtStride(const Scenario& s) {
  const double dt = sim::WorldConfig{}.physics_dt_s;
  return std::max(1, static_cast<int>(std::lround(1.0 / (s.output.gt_rate_hz * dt))));
}

std::vector<TumPose> TruthPoses(const sim::Trajectory& truth, int stride) {
  std::vector<TumPose> out;
  if (truth.empty()) return out;
  stride = std::max(stride, 1);
  for (std::size_t i = 0; i < truth.size(); i += stride) {
    out.push_back({msgs::NsToSeconds(truth[i].t_ns), truth[i].p_world_body, truth[i].q_world_body});
  }
  if ((truth.size() - 1) % stride != 0) {
    const auto& b = truth.back();
    out.push_back({msgs::NsToSeconds(b.t_ns), b.p_world_body, b.q_world_body});
  }
  return out;
}

FlownScenario FlyScenario(const Scenario& s, bool render_model, const FlightStages& stages) {
  FlownScenario f;
  const auto done = [&](const char* stage, Clock::time_point t0, const scenes::Forest& forest) {
    f.stage_seconds[stage] = Since(t0);
    if (stages.after_stage) stages.after_stage(stage, f.stage_seconds[stage], forest, f);
  };
  auto t0 = Clock::now();
  scenes::Forest forest = MakeForest(s);
  done("scene", t0, forest);

  t0 = Clock::now();
  f.world = std::make_unique<const sim::World>(std::move(forest), WorldConfigFor(s, render_model));
  done("world", t0, f.world->forest());

  t0 = Clock::now();
  f.reference = sim::PlanFlight(*f.world, s.flight);
  done("plan", t0, f.world->forest());

  t0 = Clock::now();
  f.flight = sim::Fly(*f.world, f.reference, FlightConfigFor(s), stages.progress);
  done("flight", t0, f.world->forest());
  return f;
}

}  // namespace sylva::eval
