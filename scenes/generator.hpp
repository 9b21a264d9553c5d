#pragma once
// The seeded procedural forest generator.

#include <cstdint>

#include "scenes/forest.hpp"
#include "scenes/stand.hpp"

namespace sylva::scenes {

// Generates a forest of `size_x` x `size_y` metres. Same (config, size, seed) -> identical forest.
// The config must be valid (`ValidateStand`); throws std::invalid_argument otherwise.
Forest GenerateForest(const StandConfig& config, double size_x, double size_y, std::uint64_t seed);

// Empty when valid; otherwise one message naming the field and the rule it breaks.
std::string ValidateStand(const StandConfig& config);

}  // namespace sylva::scenes
