#pragma once
// Terrain heightfields: a tilted plane (the stand's slope) plus smooth fractal relief.

#include "random/rng.hpp"
#include "scenes/forest.hpp"
#include "scenes/stand.hpp"

namespace sylva::scenes {

// A heightfield covering [-size_x/2, size_x/2] x [-size_y/2, size_y/2] at the stand's
// resolution; heights are relative to the value at the centre (which is 0).
Terrain GenerateTerrain(const StandConfig& config, double size_x, double size_y, random::Rng rng);

}  // namespace sylva::scenes
