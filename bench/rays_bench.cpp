// Ray-cast throughput against the default 1 ha forest (eval::DefaultScenario, sim::World without
// the render model): sim::RayCaster::Cast (one ray at a time) and ::CastBatch (16-wide packets),
// on one thread and on two, each thread casting its own slice of a precomputed ray set.
//
// Ray sets (fixed seed, built once, outside the timed loops), 8 scan positions each:
//   over_canopy_30m   origins 30 m above the ground, over the forest (the lawn-mower survey)
//   under_canopy_3m   origins 3 m above the ground, in free space under the crowns
// and two direction patterns per scan:
//   vlp32c  32 channels from -25 to +15 deg elevation x 1800 azimuths (0.2 deg, one 10 Hz
//           revolution), in firing order (all channels at one azimuth, then the next azimuth)
//   sphere  57,600 directions uniformly random on the unit sphere
// Maximum range 200 m (the VLP-32C's). Target: >= 3 M rays/s per thread.

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "bench/bench_support.hpp"
#include "random/rng.hpp"
#include "sim/world/ray_caster.hpp"
#include "sim/world/world.hpp"

namespace sylva::bench {
namespace {

constexpr double kSide_m = 100;  // the default 1 ha forest
constexpr std::uint64_t kSeed = 1;
constexpr int kScans = 8;      // scan positions per ray set
constexpr int kChannels = 32;  // VLP-32C
constexpr double kElevationMin_deg = -25, kElevationMax_deg = 15;
constexpr int kAzimuths = 1800;  // 0.2 deg steps
constexpr double kMaxRange_m = 200;
constexpr double kOriginSpread_m = 35;    // scan positions within +-35 m of the forest centre
constexpr double kFreeRadius_m = 0.5;     // a scan position has nothing closer than this
constexpr std::size_t kChunkRays = 2048;  // rays cast per benchmark iteration
constexpr double kTargetRaysPerSecond = 3e6;
constexpr double kPi = 3.14159265358979323846;

enum class Height { kOverCanopy30m, kUnderCanopy3m };
enum class Pattern { kVlp32c, kSphere };

struct Chunk {
  std::vector<Eigen::Vector3d> origins, directions;
};
struct RaySet {
  std::vector<Chunk> chunks;
};

// Height of the scan positions above the ground (m).
double OriginAboveGround(Height h) { return h == Height::kOverCanopy30m ? 30.0 : 3.0; }
const char* HeightName(Height h) {
  return h == Height::kOverCanopy30m ? "over_canopy_30m" : "under_canopy_3m";
}
const char* PatternName(Pattern p) { return p == Pattern::kVlp32c ? "vlp32c" : "sphere"; }

// A scan position at the given height above the ground with free space around it.
Eigen::Vector3d ScanOrigin(const sim::World& world, Height height, random::Rng* rng) {
  Eigen::Vector3d o;
  do {
    const double x = rng->Uniform(-kOriginSpread_m, kOriginSpread_m);
    const double y = rng->Uniform(-kOriginSpread_m, kOriginSpread_m);
    o = Eigen::Vector3d(x, y, world.GroundHeight(x, y) + OriginAboveGround(height));
  } while (world.rays().Nearest(o, kFreeRadius_m).found);
  return o;
}

std::vector<Eigen::Vector3d> ScanDirections(Pattern pattern, random::Rng* rng) {
  std::vector<Eigen::Vector3d> dirs;
  dirs.reserve(std::size_t{kChannels} * kAzimuths);
  if (pattern == Pattern::kVlp32c) {
    for (int a = 0; a < kAzimuths; ++a) {
      const double azimuth = 2 * kPi * a / kAzimuths;
      for (int c = 0; c < kChannels; ++c) {
        const double el_deg =
            kElevationMin_deg + (kElevationMax_deg - kElevationMin_deg) * c / (kChannels - 1);
        const double el = el_deg * kPi / 180;
        dirs.emplace_back(std::cos(el) * std::cos(azimuth), std::cos(el) * std::sin(azimuth),
                          std::sin(el));
      }
    }
  } else {
    for (int i = 0; i < kChannels * kAzimuths; ++i) {
      const double z = rng->Uniform(-1, 1), phi = rng->Uniform(0, 2 * kPi);
      const double r = std::sqrt(1 - z * z);
      dirs.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
    }
  }
  for (auto& d : dirs) {
    d.normalize();
  }
  return dirs;
}

RaySet MakeRaySet(const sim::World& world, Height height, Pattern pattern) {
  random::Rng rng(kSeed,
                  std::string("rays_bench/") + HeightName(height) + "/" + PatternName(pattern));
  RaySet set;
  Chunk chunk;
  for (int s = 0; s < kScans; ++s) {
    const Eigen::Vector3d origin = ScanOrigin(world, height, &rng);
    for (const Eigen::Vector3d& d : ScanDirections(pattern, &rng)) {
      chunk.origins.push_back(origin);
      chunk.directions.push_back(d);
      if (chunk.origins.size() == kChunkRays) {
        set.chunks.push_back(std::move(chunk));
        chunk = Chunk{};
      }
    }
  }
  if (!chunk.origins.empty()) {
    set.chunks.push_back(std::move(chunk));
  }
  return set;
}

// One ray set per (height, pattern), built on first use and shared by the threads.
const RaySet& SharedRays(Height height, Pattern pattern) {
  static std::mutex mutex;
  static std::unique_ptr<const RaySet> cache[2][2];
  const sim::World& world = SharedWorld(kSide_m);
  const std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[static_cast<int>(height)][static_cast<int>(pattern)];
  if (!slot) {
    slot = std::make_unique<const RaySet>(MakeRaySet(world, height, pattern));
  }
  return *slot;
}

// This thread's contiguous slice of the chunks: [first, last).
std::pair<std::size_t, std::size_t> Slice(std::size_t chunks, const benchmark::State& state) {
  const auto t = static_cast<std::size_t>(state.thread_index());
  const auto n = static_cast<std::size_t>(state.threads());
  return {chunks * t / n, chunks * (t + 1) / n};
}

void Report(benchmark::State& state, std::int64_t rays, std::int64_t hits) {
  using benchmark::Counter;
  state.SetItemsProcessed(rays);  // items_per_second: rays/s of all threads together
  state.counters["rays_per_s_per_thread"] =
      Counter(static_cast<double>(rays), Counter::kIsRate | Counter::kAvgThreads);
  state.counters["hit_fraction"] = Counter(
      rays > 0 ? static_cast<double>(hits) / static_cast<double>(rays) : 0.0, Counter::kAvgThreads);
}

void BenchCast(benchmark::State& state, Height height, Pattern pattern) {
  const sim::RayCaster& caster = SharedWorld(kSide_m).rays();
  const RaySet& set = SharedRays(height, pattern);
  const auto [first, last] = Slice(set.chunks.size(), state);
  std::size_t k = first;
  std::int64_t rays = 0, hits = 0;
  for (auto _ : state) {
    const Chunk& chunk = set.chunks[k];
    for (std::size_t i = 0; i < chunk.origins.size(); ++i) {
      const sim::RayHit hit = caster.Cast(chunk.origins[i], chunk.directions[i], 0.0, kMaxRange_m);
      hits += hit.hit;
    }
    rays += static_cast<std::int64_t>(chunk.origins.size());
    if (++k == last) {
      k = first;
    }
  }
  Report(state, rays, hits);
}

void BenchCastBatch(benchmark::State& state, Height height, Pattern pattern) {
  const sim::RayCaster& caster = SharedWorld(kSide_m).rays();
  const RaySet& set = SharedRays(height, pattern);
  const auto [first, last] = Slice(set.chunks.size(), state);
  std::size_t k = first;
  std::int64_t rays = 0, hits = 0;
  std::vector<sim::RayHit> results;
  for (auto _ : state) {
    const Chunk& chunk = set.chunks[k];
    caster.CastBatch(chunk.origins, chunk.directions, kMaxRange_m, &results);
    for (const sim::RayHit& hit : results) {
      hits += hit.hit;
    }
    rays += static_cast<std::int64_t>(chunk.origins.size());
    if (++k == last) {
      k = first;
    }
  }
  Report(state, rays, hits);
}

std::string CaseName(const char* method, Height h, Pattern p) {
  return std::string(method) + "/" + HeightName(h) + "/" + PatternName(p);
}

}  // namespace
}  // namespace sylva::bench

int main(int argc, char** argv) {
  namespace sb = sylva::bench;
  std::vector<sb::Ratio> targets, ratios;  // targets are printed first
  const auto full = [](const std::string& name, int threads) {
    return name + "/real_time/threads:" + std::to_string(threads);
  };
  for (sb::Height h : {sb::Height::kOverCanopy30m, sb::Height::kUnderCanopy3m}) {
    for (sb::Pattern p : {sb::Pattern::kVlp32c, sb::Pattern::kSphere}) {
      const std::string cast = sb::CaseName("Cast", h, p), batch = sb::CaseName("CastBatch", h, p);
      // UseRealTime: rays/s are wall-clock, so two threads show the real aggregate throughput.
      benchmark::RegisterBenchmark(cast.c_str(), sb::BenchCast, h, p)
          ->Threads(1)
          ->Threads(2)
          ->UseRealTime();
      benchmark::RegisterBenchmark(batch.c_str(), sb::BenchCastBatch, h, p)
          ->Threads(1)
          ->Threads(2)
          ->UseRealTime();
      const std::string where = std::string(sb::HeightName(h)) + "/" + sb::PatternName(p);
      for (const std::string& method : {cast, batch}) {
        for (int threads : {1, 2}) {
          targets.push_back({method + " " + std::to_string(threads) + "T: rays/s per thread / 3 M",
                             full(method, threads), "", "rays_per_s_per_thread",
                             sb::kTargetRaysPerSecond});
        }
      }
      ratios.push_back({"CastBatch / Cast rays/s, 1 thread, " + where, full(batch, 1),
                        full(cast, 1), "items_per_second"});
      ratios.push_back({"Cast 2 threads / 1 thread rays/s, " + where, full(cast, 2), full(cast, 1),
                        "items_per_second"});
      ratios.push_back({"CastBatch 2 threads / 1 thread rays/s, " + where, full(batch, 2),
                        full(batch, 1), "items_per_second"});
    }
  }
  targets.insert(targets.end(), ratios.begin(), ratios.end());
  return sb::RunWithRatios(argc, argv, std::move(targets));
}
