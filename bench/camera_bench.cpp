// Camera rendering speed: sim::CameraRenderer::Render (MuJoCo offscreen on headless EGL, one pass
// for RGB and the Truth's depth and instances, frustum and distance culling) on the default 1 ha
// forest, 640 x 480, from over the canopy (30 m above ground, pitched 30 deg down) and from under
// it (3 m, level). Target (issue 3): stereo at 10 Hz + multispectral at 15 Hz = 35 frames/s on 2
// cores. Counters: frames_per_s, geoms_drawn, triangles (of the colour pass).

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include "bench/bench_support.hpp"
#include "sim/sensors/camera.hpp"

namespace sylva::bench {
namespace {

double ProcessCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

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
  T.linear() =
      Eigen::AngleAxisd(pitch_deg * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix() *
      level;
  T.translation() = p;
  return T;
}

void BenchRender(benchmark::State& state, double height_m, double pitch_deg) {
  const sim::World& w = RenderWorld();
  static std::unique_ptr<sim::CameraRenderer> renderer = std::make_unique<sim::CameraRenderer>(w);
  const sim::CameraConfig c;
  const Eigen::Isometry3d T = Pose({-20, 5, w.GroundHeight(-20, 5) + height_m}, pitch_deg);
  int drawn = 0;
  long triangles = 0;
  for (auto _ : state) {
    const sim::CameraFrame f = renderer->Render(T, c);
    drawn = f.geoms_drawn;
    triangles = f.triangles_drawn;
    benchmark::DoNotOptimize(f.rgb.data());
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["geoms_drawn"] = drawn;
  state.counters["triangles"] = static_cast<double>(triangles);
  state.SetLabel(renderer->gl_renderer());
}

// One second of the payload's cameras, as the export makes it: 10 stereo pairs (left with Truth,
// right RGB only) and 15 multispectral frames (R, G, NIR in one pass), each with its imaging
// noise, spread over `threads` renderers. Counters: realtime_factor (camera seconds per second),
// cpu_s (CPU seconds of all threads per camera second).
void BenchPayloadSecond(benchmark::State& state) {
  const sim::World& w = RenderWorld();
  const int threads = static_cast<int>(state.range(0));
  static std::vector<std::unique_ptr<sim::CameraRenderer>> renderers;
  while (static_cast<int>(renderers.size()) < threads) {
    const int slot = static_cast<int>(renderers.size());
    renderers.push_back(std::make_unique<sim::CameraRenderer>(w, slot, threads));
  }
  const sim::CameraConfig c;
  const double z = w.GroundHeight(-20, 5) + 30;
  struct Frame {
    int kind;  // 0 left, 1 right, 2 multispectral
    double t;
  };
  std::vector<Frame> frames;
  for (int i = 0; i < 10; ++i) frames.push_back({0, i / 10.0}), frames.push_back({1, i / 10.0});
  for (int i = 0; i < 15; ++i) frames.push_back({2, i / 15.0});
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    std::atomic<std::size_t> next{0};
    auto work = [&](int thread) {
      for (std::size_t k; (k = next++) < frames.size();) {
        const Frame& fr = frames[k];
        // Flying east at 3 m/s; the right camera 0.25 m to the right.
        const Eigen::Isometry3d T =
            Pose({-20 + 3 * fr.t, 5 - (fr.kind == 1 ? 0.25 : 0.0), z}, 30.0);
        sim::CameraFrame f = renderers[thread]->Render(
            T, c, fr.kind == 0, nullptr, 0, fr.kind == 2 ? sim::Bands::kRgn : sim::Bands::kRgb);
        sim::ApplyImaging(c, 1,
                          fr.kind == 0   ? "left"
                          : fr.kind == 1 ? "right"
                                         : "multispectral",
                          static_cast<int>(k), &f.rgb);
        benchmark::DoNotOptimize(f.rgb.data());
      }
      renderers[thread]->Release();
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
    work(0);
    for (auto& t : pool) t.join();
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  // CPU seconds of every thread (the renderers and llvmpipe's rasteriser threads) per camera
  // second.
  state.counters["cpu_s"] = (ProcessCpuSeconds() - cpu0) / static_cast<double>(state.iterations());
}

}  // namespace
}  // namespace sylva::bench

int main(int argc, char** argv) {
  namespace sb = sylva::bench;
  // Two renderers first: they open the two displays as `sylva export -j 2` does (one llvmpipe
  // rasteriser thread each), and the one-renderer figures below then run on those displays.
  benchmark::RegisterBenchmark("PayloadSecond", sb::BenchPayloadSecond)
      ->Arg(2)
      ->Arg(1)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("Render/over_canopy_30m", sb::BenchRender, 30.0, 30.0)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("Render/under_canopy_3m", sb::BenchRender, 3.0, 0.0)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  return sb::RunWithRatios(argc, argv,
                           {{"Over-canopy frames/s / 35 (stereo 10 Hz + multispectral 15 Hz)",
                             "Render/over_canopy_30m/real_time", "", "frames_per_s", 35},
                            {"Payload cameras real-time factor on 2 threads (target 1)",
                             "PayloadSecond/2/real_time", "", "realtime_factor", 1},
                            {"2 threads / 1 thread", "PayloadSecond/2/real_time",
                             "PayloadSecond/1/real_time", "realtime_factor", 0}});
}
