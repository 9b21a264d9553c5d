#pragma once
// Builds one tree's geometry from a species template: a tapered trunk of stacked cylinders,
// branches (capsules) and a crown made of foliage clumps (ellipsoids), or a dead snag.

#include <vector>

#include "random/rng.hpp"
#include "scenes/forest.hpp"
#include "scenes/stand.hpp"

namespace sylva::scenes {

struct TreeSpec {
  const Species* species = nullptr;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // stem base on the terrain
  double dbh_m = 0.3;
  double height_m = 20;
  bool dead = false;
  bool charred = false;  // burned stand: dead wood is charred
};

// Chapman-Richards height (m) of a species at a DBH (cm), without the residual.
double AllometricHeight(const Species& s, double dbh_cm);

// Trunk radius (m) at height h above the base (butt swell below 1.3 m, taper above).
double TrunkRadius(const Species& s, double dbh_m, double height_m, double h);

// Appends the tree's objects (trunk; crown or dead branches) to `forest`, assigning instance ids
// from `*next_id`, and its inventory record to forest->trees.
void BuildTree(const TreeSpec& spec, random::Rng* rng, std::uint32_t* next_id, Forest* forest);

}  // namespace sylva::scenes
