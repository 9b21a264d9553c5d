#include "scenes/materials.hpp"

namespace sylva::scenes {

const std::vector<Material>& MaterialLibrary() {
  // name, rgb albedo, NIR reflectance, LiDAR reflectivity at 903 nm
  static const std::vector<Material> kLibrary = {
      {"soil", {0.30, 0.22, 0.15}, 0.32, 0.30},
      {"litter", {0.28, 0.20, 0.12}, 0.35, 0.34},
      {"needle_litter", {0.35, 0.25, 0.15}, 0.38, 0.37},
      {"ash", {0.08, 0.08, 0.08}, 0.06, 0.06},
      {"bark_pine", {0.25, 0.15, 0.10}, 0.35, 0.33},
      {"bark_broadleaf", {0.22, 0.20, 0.17}, 0.30, 0.29},
      {"bark_birch", {0.70, 0.68, 0.62}, 0.60, 0.55},
      {"bark_eucalyptus", {0.55, 0.50, 0.42}, 0.45, 0.44},
      {"dead_wood", {0.40, 0.33, 0.25}, 0.45, 0.44},
      {"charred_wood", {0.05, 0.05, 0.05}, 0.05, 0.05},
      {"foliage_pine", {0.05, 0.12, 0.04}, 0.40, 0.38},
      {"foliage_broadleaf", {0.06, 0.18, 0.05}, 0.50, 0.48},
      {"foliage_eucalyptus", {0.08, 0.15, 0.10}, 0.42, 0.41},
      {"shrub", {0.07, 0.16, 0.05}, 0.45, 0.43},
      {"grass", {0.25, 0.28, 0.10}, 0.40, 0.39},
      {"rock", {0.40, 0.40, 0.38}, 0.42, 0.40},
  };
  return kLibrary;
}

}  // namespace sylva::scenes
