// Camera rendering speed: sim::CameraRenderer::Render (MuJoCo offscreen on headless EGL, RGB +
// depth + instance passes, frustum and distance culling) on the default 1 ha forest, 640 x 480,
// from over the canopy (30 m above ground, pitched 30 deg down) and from under it (3 m, level).
// Target (issue 3): stereo at 10 Hz + multispectral at 15 Hz = 35 frames/s on 2 cores.
// Counters: frames_per_s, geoms_drawn.

#include <benchmark/benchmark.h>

#include <memory>

#include "bench/bench_support.hpp"
#include "sim/camera.hpp"

namespace sylva::bench {
namespace {

const sim::World& RenderWorld() {
  static const sim::World world(DefaultForest(100), sim::WorldConfig{});
  return world;
}

// OpenCV camera at `p` looking along +x, pitched down by `pitch_deg`.
Eigen::Isometry3d Pose(const Eigen::Vector3d& p, double pitch_deg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d level;
  level.col(0) = Eigen::Vector3d(0, -1, 0);
  level.col(1) = Eigen::Vector3d(0, 0, -1);
  level.col(2) = Eigen::Vector3d(1, 0, 0);
  T.linear() = Eigen::AngleAxisd(pitch_deg * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix() * level;
  T.translation() = p;
  return T;
}

void BenchRender(benchmark::State& state, double height_m, double pitch_deg) {
  const sim::World& w = RenderWorld();
  static std::unique_ptr<sim::CameraRenderer> renderer = std::make_unique<sim::CameraRenderer>(w);
  const sim::CameraConfig c;
  const Eigen::Isometry3d T = Pose({-20, 5, w.GroundHeight(-20, 5) + height_m}, pitch_deg);
  int drawn = 0;
  for (auto _ : state) {
    const sim::CameraFrame f = renderer->Render(T, c);
    drawn = f.geoms_drawn;
    benchmark::DoNotOptimize(f.rgb.data());
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["geoms_drawn"] = drawn;
  state.SetLabel(renderer->gl_renderer());
}

}  // namespace
}  // namespace sylva::bench

int main(int argc, char** argv) {
  namespace sb = sylva::bench;
  benchmark::RegisterBenchmark("Render/over_canopy_30m", sb::BenchRender, 30.0, 30.0)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("Render/under_canopy_3m", sb::BenchRender, 3.0, 0.0)->Unit(benchmark::kMillisecond)->UseRealTime();
  return sb::RunWithRatios(argc, argv, {{"Over-canopy frames/s / 35 (stereo 10 Hz + multispectral 15 Hz)",
                                          "Render/over_canopy_30m/real_time", "", "frames_per_s", 35}});
}
