#pragma once
// Top-down picture of a forest: terrain hillshade, objects coloured by semantic class, an
// optional flown path, a legend and a scale bar. Written as PNG.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "scenes/forest.hpp"

namespace sylva::scenes {

struct TopdownOptions {
  double pixels_per_m = 0;  // 0: fit the longer side into max_side_px
  int max_side_px = 1400;
  std::string title;                  // drawn above the map; empty: stand, size and seed
  std::vector<Eigen::Vector3d> path;  // world positions (m), drawn as a line with start/end marks
  std::string path_label = "flown path";
};

// Colour of a class in pictures (sRGB 0..1).
Eigen::Vector3d ClassColour(SemanticClass c);

// Renders and writes `png_path`; throws std::runtime_error naming the file on failure.
void WriteTopdownPng(const Forest& forest, const TopdownOptions& options,
                     const std::string& png_path);

}  // namespace sylva::scenes
