#pragma once
// The built-in material library: RGB albedo, NIR reflectance and 903 nm LiDAR reflectivity of
// the surfaces found in a forest (typical values from vegetation spectra: foliage is dark in red,
// bright in NIR; ash is dark everywhere).

#include <vector>

#include "scenes/forest.hpp"

namespace sylva::scenes {

const std::vector<Material>& MaterialLibrary();

}  // namespace sylva::scenes
