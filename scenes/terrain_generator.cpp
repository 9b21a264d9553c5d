#include "scenes/terrain_generator.hpp"

#include <cmath>
#include <vector>

namespace sylva::scenes {
namespace {

struct Wave {
  double kx, ky, amplitude, phase;  // wave vector (rad/m), amplitude (m), phase (rad)
};

// Four octaves of three randomly oriented sinusoids; amplitude halves with each octave.
std::vector<Wave> DrawRelief(const StandConfig& c, random::Rng* rng) {
  std::vector<Wave> waves;
  double wavelength = c.relief_wavelength_m, amplitude = c.relief_m / 3.0;
  for (int octave = 0; octave < 4; ++octave) {
    for (int i = 0; i < 3; ++i) {
      const double dir = rng->Uniform(0, 2 * M_PI);
      const double k = 2 * M_PI / (wavelength * rng->Uniform(0.8, 1.25));
      waves.push_back({k * std::cos(dir), k * std::sin(dir), amplitude, rng->Uniform(0, 2 * M_PI)});
    }
    wavelength *= 0.5;
    amplitude *= 0.5;
  }
  return waves;
}

}  // namespace

Terrain GenerateTerrain(const StandConfig& c, double size_x, double size_y, random::Rng rng) {
  Terrain t;
  t.nx = static_cast<int>(std::ceil(size_x / c.terrain_resolution_m)) + 1;
  t.ny = static_cast<int>(std::ceil(size_y / c.terrain_resolution_m)) + 1;
  t.dx = size_x / (t.nx - 1);
  t.dy = size_y / (t.ny - 1);
  t.x0 = -size_x / 2;
  t.y0 = -size_y / 2;

  const double slope_dir = rng.Uniform(0, 2 * M_PI);
  const double gx = c.slope_pct / 100.0 * std::cos(slope_dir);
  const double gy = c.slope_pct / 100.0 * std::sin(slope_dir);
  const std::vector<Wave> waves = DrawRelief(c, &rng);
  auto height = [&](double x, double y) {
    double h = gx * x + gy * y;
    for (const Wave& w : waves) h += w.amplitude * std::sin(w.kx * x + w.ky * y + w.phase);
    return h;
  };
  const double h_centre = height(0, 0);
  t.heights.resize(static_cast<std::size_t>(t.nx) * t.ny);
  for (int iy = 0; iy < t.ny; ++iy) {
    for (int ix = 0; ix < t.nx; ++ix) {
      t.heights[iy * t.nx + ix] = height(t.x0 + ix * t.dx, t.y0 + iy * t.dy) - h_centre;
    }
  }
  return t;
}

}  // namespace sylva::scenes
