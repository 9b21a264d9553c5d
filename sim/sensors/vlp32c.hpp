#pragma once
// Velodyne VLP-32C geometry and timing (user manual 63-9325 Rev C; docs/sensors.md): the beam table
// (elevation and azimuth offset per laser id) and the firing schedule (pairs every 2.304 us, 16
// firings + recharge = one 55.296 us sequence = one data block).

#include <array>

namespace sylva::sim {

struct LaserBeam {
  double elevation_deg;       // above the sensor's xy plane
  double azimuth_offset_deg;  // the laser points at block azimuth + offset (manual convention)
};

constexpr int kVlp32cLasers = 32;
constexpr double kFiringSequenceUs = 55.296;  // one data block
constexpr double kFiringPairUs = 2.304;       // between consecutive firings of a sequence

// Laser id -> beam, as in docs/sensors.md.
const std::array<LaserBeam, kVlp32cLasers>& Vlp32cBeams();

// Time of laser `laser` in firing sequence `sequence` after the first firing of sequence 0 (us):
// t(b, c) = b * 55.296 + floor(c / 2) * 2.304.
constexpr double FiringTimeUs(int sequence, int laser) {
  return sequence * kFiringSequenceUs + (laser / 2) * kFiringPairUs;
}

}  // namespace sylva::sim
