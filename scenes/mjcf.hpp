#pragma once
// MJCF export: the forest as a MuJoCo model (static geoms on the world body plus an hfield
// terrain), loadable by MuJoCo's own viewer (`simulate scene.xml`) and by sim::World.

#include <string>

#include "scenes/forest.hpp"

namespace sylva::scenes {

struct MjcfOptions {
  std::string model_name = "sylva_forest";
  // Extra MJCF placed inside <worldbody> after the forest (for example a mocap UAV body).
  std::string extra_worldbody;
  int offscreen_width = 1280;  // offscreen framebuffer (cameras render into it)
  int offscreen_height = 960;
  std::string hfield_file = "terrain.hfield";  // the terrain, written by TerrainHfield()
  // Extra MJCF placed inside <asset> (for example mesh declarations).
  std::string extra_assets;
  // false: the objects' parts are left out (a caller that draws them as meshes of its own adds
  // its geoms through extra_worldbody).
  bool include_parts = true;
  // false: no heightfield (a caller that draws the terrain as meshes of its own adds them).
  bool include_terrain = true;
};

// MuJoCo's custom binary heightfield file: int32 nrow, int32 ncol, then nrow*ncol float32
// elevations normalised to [0, 1] (MuJoCo 2.2 has no inline elevation attribute).
std::string TerrainHfield(const Terrain& terrain);

// The sky: linear RGB at the zenith and at the horizon (the MJCF's gradient skybox, and the sky
// the cameras paint where they see no geometry).
constexpr double kSkyZenithRgb[3] = {0.55, 0.7, 0.9};
constexpr double kSkyHorizonRgb[3] = {0.9, 0.93, 0.97};

// The MJCF material every forest geom uses (nearly matte; colours come from each geom's rgba).
constexpr const char* kMatteMaterial = "matte";

// A material's colour as an MJCF rgba attribute value.
std::string MjcfRgba(const Material& material);

// Writes DIR/scene.xml and DIR/terrain.hfield (what MuJoCo's viewer needs).
void WriteMjcf(const Forest& forest, const std::string& dir, const MjcfOptions& options = {});

// Geom order: geom 0 is the terrain, then every part of every object in forest order, so
// geom id g >= 1 maps to the (g-1)-th part. Canopy geoms are in geom group 1 (so a viewer can
// hide the canopy to look under it), everything else in group 0 (shown by default).
std::string ForestToMjcf(const Forest& forest, const MjcfOptions& options = {});

}  // namespace sylva::scenes
