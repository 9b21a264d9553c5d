// World build, stage by stage, for the default forest at 1 ha and 4 ha:
//   EmbreeBuild  sim::RayCaster construction: the parts' exact shapes and the terrain's triangles
//                in one Embree BVH (Embree uses all cores)
//   RenderModel  MuJoCo render model: sim::BuildRenderMjcf (merged meshes, two levels of detail,
//                tiles of small objects, with the UAV's visual body, as sim::World does)
//                compiled by sim::LoadMjcfString
//   World        the whole sim::World constructor, with and without the render model
// Counters: primitives, terrain triangles, geoms, and the per-stage seconds that sim::World
// reports.

#include <benchmark/benchmark.h>

#include <chrono>
#include <string>
#include <vector>

#include "bench/bench_support.hpp"
#include "scenes/mjcf.hpp"
#include "sim/world/mujoco_support.hpp"
#include "sim/world/ray_caster.hpp"
#include "sim/world/render_model.hpp"
#include "sim/world/uav.hpp"
#include "sim/world/world.hpp"

namespace sylva::bench {
namespace {

constexpr double kSides_m[] = {100, 200};  // 1 ha and 4 ha

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Seconds averaged over iterations, for per-stage figures measured inside one iteration.
benchmark::Counter AvgSeconds(double total_s) {
  return benchmark::Counter(total_s, benchmark::Counter::kAvgIterations);
}

void BenchEmbreeBuild(benchmark::State& state, double side_m) {
  const scenes::Forest& forest = SharedForest(side_m);
  sim::RayCasterStats stats;
  for (auto _ : state) {
    const sim::RayCaster rays(forest);
    stats = rays.stats();
    benchmark::DoNotOptimize(&rays);
  }
  state.counters["primitives"] = static_cast<double>(stats.primitives);
  state.counters["terrain_triangles"] = static_cast<double>(stats.terrain_triangles);
}

void BenchRenderModel(benchmark::State& state, double side_m) {
  const scenes::Forest& forest = SharedForest(side_m);
  const sim::WorldConfig world_config;  // the UAV and payload pitch sim::World uses
  double mjcf_s = 0, compile_s = 0, mjcf_mb = 0;
  int geoms = 0;
  for (auto _ : state) {
    auto t0 = Clock::now();
    const sim::RenderMjcf mjcf = sim::BuildRenderMjcf(
        forest, sim::UavVisualMjcf(world_config.uav, world_config.payload_pitch_deg),
        world_config.render);
    mjcf_s += Since(t0);
    t0 = Clock::now();
    const sim::MjModelPtr model = sim::LoadMjcfString(mjcf.xml, "render model", mjcf.files);
    compile_s += Since(t0);
    geoms = model->ngeom;
    mjcf_mb = static_cast<double>(mjcf.xml.size()) * 1e-6;
  }
  state.counters["geoms"] = geoms;
  state.counters["mjcf_MB"] = mjcf_mb;
  state.counters["mjcf_text_s"] = AvgSeconds(mjcf_s);
  state.counters["compile_s"] = AvgSeconds(compile_s);
}

void BenchWorld(benchmark::State& state, double side_m, bool render_model) {
  sim::WorldConfig config;
  config.build_render_model = render_model;
  sim::WorldBuildStats sum;
  for (auto _ : state) {
    state.PauseTiming();
    scenes::Forest forest = SharedForest(side_m);  // World takes its forest by value
    state.ResumeTiming();
    const sim::World world(std::move(forest), config);
    const sim::WorldBuildStats& s = world.build_stats();
    sum.embree_seconds += s.embree_seconds;
    sum.render_model_seconds += s.render_model_seconds;
    sum.physics_model_seconds += s.physics_model_seconds;
    sum.primitives = s.primitives;
  }
  state.counters["primitives"] = static_cast<double>(sum.primitives);
  state.counters["embree_s"] = AvgSeconds(sum.embree_seconds);
  state.counters["render_s"] = AvgSeconds(sum.render_model_seconds);
  state.counters["physics_s"] = AvgSeconds(sum.physics_model_seconds);
}

std::string Name(const std::string& what, double side_m) {
  return what + "/" + HectareName(side_m);
}
std::string WorldName(double side_m, bool render_model) {
  return Name("World", side_m) + (render_model ? "/render_model" : "/no_render_model");
}

}  // namespace
}  // namespace sylva::bench

int main(int argc, char** argv) {
  namespace sb = sylva::bench;
  // Grouped by stage, so that the table prints one header per stage. All wall-clock
  // (UseRealTime): the Embree build runs on all cores, the other stages on one, and the ratios
  // compare them.
  for (double side_m : sb::kSides_m) {
    benchmark::RegisterBenchmark(sb::Name("EmbreeBuild", side_m).c_str(), sb::BenchEmbreeBuild,
                                 side_m)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  for (double side_m : sb::kSides_m) {
    benchmark::RegisterBenchmark(sb::Name("RenderModel", side_m).c_str(), sb::BenchRenderModel,
                                 side_m)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  for (double side_m : sb::kSides_m) {
    for (bool render_model : {false, true}) {
      benchmark::RegisterBenchmark(sb::WorldName(side_m, render_model).c_str(), sb::BenchWorld,
                                   side_m, render_model)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  }
  const auto run = [](const std::string& name) { return name + "/real_time"; };
  const std::string embree1 = run(sb::Name("EmbreeBuild", 100)),
                    embree4 = run(sb::Name("EmbreeBuild", 200));
  const std::string render1 = run(sb::Name("RenderModel", 100)),
                    render4 = run(sb::Name("RenderModel", 200));
  std::vector<sb::Ratio> ratios = {
      {"Embree build 4 ha / 1 ha", embree4, embree1},
      {"Render model 4 ha / 1 ha", render4, render1},
      {"Render model / Embree build, 1 ha", render1, embree1},
      {"Render model / Embree build, 4 ha", render4, embree4},
  };
  for (double side_m : sb::kSides_m) {
    ratios.push_back({"World with / without render model, " + sb::HectareName(side_m),
                      run(sb::WorldName(side_m, true)), run(sb::WorldName(side_m, false))});
  }
  return sb::RunWithRatios(argc, argv, std::move(ratios));
}
