#pragma once
// The MuJoCo model the cameras render, tessellated for the image rather than for the LiDAR. A CPU
// renderer (llvmpipe) pays about 10 microseconds per drawn geom and 100 to 150 nanoseconds per
// triangle before it draws a pixel (the default forest's tiles drawn at 64 x 48, on a 2.25 GHz
// Zen 2 core; the camera's program shading, then the fixed pipeline), so every tile (tile_m
// square) is one mesh geom per level of detail, holding all its objects' surfaces whatever their
// materials: few draws, and tiles small enough that culling and the level of detail follow the
// view closely.
//
// A surface is one object's parts of one material. Each has a texel of its own in three textures
// of the same layout, and every vertex of its triangles carries that texel's coordinates:
// - kColourTexture: the material's RGB albedo (scaled: see RenderMjcf::albedo_scale);
// - kRgnTexture: its R, G and NIR reflectance, for the multispectral camera;
// - kTruthTexture: the surface's index, encoded (EncodeSurface), for the Truth.
// The camera takes a pixel's colour and its Truth from the same triangles (in one pass, or in two
// drawing the same geoms with the other texture): the Truth sees exactly the triangles drawn, and
// a pixel's surface names its object and material exactly. The tile is also the level-of-detail
// group: the camera picks one level per tile, and culls the tiles whose box is out of view. The
// terrain is meshes too (terrain_tile_m squares, the LiDAR's triangulation, drawn at every
// distance, each a group for its box), on a surface of its own (instance 0): no heightfield, and
// no pass draws anything without a surface texel but the dynamic agents.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "scenes/forest.hpp"
#include "sim/world/tessellation.hpp"

namespace sylva::sim {

struct RenderModelConfig {
  // Levels of detail, finest first (close up: trunks beside an under-canopy flight). Each surface
  // is tessellated at every level; the camera draws the coarsest whose chord error projects to at
  // most CameraConfig::lod_pixel_error pixels.
  std::vector<TessellationConfig> levels{
      {0.05, 6, 16}, {0.08, 5, 14}, {0.13, 5, 12}, {0.2, 4, 8}, {0.32, 3, 6}};
  // Parts thinner than this fraction of a level's chord error are left out of that level: a
  // cylinder or capsule of diameter, or an ellipsoid of largest diameter, at most
  // detail_fraction x max_error_m. Where the camera draws the level, such a part would be a
  // sliver at most detail_fraction x lod_pixel_error pixels wide (its silhouette within the
  // level's error of its axis); the branches of a crown seen from tens of metres. The finest level
  // keeps every part (the camera draws it nearer, too, than its budget allows). 0: none.
  double detail_fraction = 0.5;
  double tile_m = 5;             // tiles: one geom per level, and the level-of-detail groups
  double terrain_tile_m = 20;    // the terrain's mesh tiles (culled, drawn at every distance)
  std::string Validate() const;  // empty when valid
};

// Approximate signed distance from `p` to a part's surface (negative inside).
double PartDistance(const scenes::Part& part, const Eigen::Vector3d& p);

// One object's parts of one material: a texel of the render model's textures.
struct RenderSurface {
  std::uint32_t object = 0;    // instance id
  std::uint16_t material = 0;  // material index
};

constexpr const char* kColourTexture = "surface_rgb";
constexpr const char* kRgnTexture = "surface_rgn";
constexpr const char* kTruthTexture = "surface_id";
// A white texel, for the geoms drawn in their own colour (the camera's dynamic agents): the camera
// draws every geom textured (see camera.cpp), and tells these by the texture's width, 1 (the
// surface textures have at least 2 texels a row).
constexpr const char* kPlainTexture = "plain";

// The Truth texel of surface `index`: index + 1 in base 255 (each channel 0..254), so that black
// is "no surface" and a colour with a channel at 255 is never a surface (the camera draws the
// agents, which have no texture, in such a flat colour).
std::array<std::uint8_t, 3> EncodeSurface(std::size_t index);
// The inverse for a read-back pixel: the surface index, or -1 (black, or a channel at 255).
std::int64_t DecodeSurface(const std::uint8_t* rgb);

// A render geom: a tile of the forest at one level of detail, or a tile of the terrain.
struct RenderGeom {
  int lod = -1;    // level of detail (0: finest); -1: drawn at every distance (the terrain)
  int group = -1;  // level-of-detail group (its tile; a terrain tile's holds only it); -1: none
};

// A level-of-detail group's bounding box.
struct LodGroup {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  // The least depth (z along a camera's optical axis) of the box's points inside that camera's
  // view: 0 when the eye is inside the box, infinity when no point is in view. The view is the
  // camera at `eye`, rotated by R_cam_world, bounded by its four side planes through the eye
  // (`planes`: normals pointing in, in the camera frame). What a level of detail costs in pixels
  // is set by the nearest part of a tile that is seen, not by a corner out of view.
  double NearestDepthInView(const Eigen::Vector3d& eye, const Eigen::Matrix3d& R_cam_world,
                            const std::array<Eigen::Vector3d, 4>& planes) const;
};

struct RenderMjcf {
  std::string xml;
  std::vector<std::pair<std::string, std::string>>
      files;                      // files the XML names: textures, meshes (MSH)
  std::vector<RenderGeom> geoms;  // render geom id -> what it is
  std::vector<LodGroup> groups;
  std::vector<RenderSurface> surfaces;  // texel index -> surface
  int texture_width =
      2;  // texels per row (at least 2): surface i at column i % width, row i / width
  // The tile geoms' rgba (grey) and the albedo textures' scale: a texel holds albedo / scale and
  // the geom's colour is scale, so that the lit colour (clamped to 1 before the texture
  // multiplies it) keeps the headroom an untextured geom of that albedo would have had.
  double albedo_scale = 1;
  std::size_t triangles = 0;  // over all meshes and levels
};

// The render model of a forest; `extra_worldbody` is appended inside <worldbody> (the UAV), whose
// geoms come after the forest's.
RenderMjcf BuildRenderMjcf(const scenes::Forest& forest, const std::string& extra_worldbody,
                           const RenderModelConfig& config = {});

}  // namespace sylva::sim
