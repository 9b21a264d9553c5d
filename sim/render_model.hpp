#pragma once
// The MuJoCo model the cameras render: the forest merged into one mesh geom per (object,
// material) and level of detail, tessellated for the image rather than for the LiDAR. A CPU
// renderer pays microseconds per geom and tens of nanoseconds per triangle, so thousands of
// primitive geoms (each a sphere or capsule at MuJoCo's global quality) cost several times more
// than a few hundred meshes of the same surfaces. Each surface comes twice, fine and coarse; the
// camera draws the one whose chord error stays under its pixel budget at the geom's distance.
// Small objects (fuel: shrubs, grass, logs; rocks) are many and each costs a draw, so they are
// merged per 10 m tile and material; a pixel on a tile geom gets its instance from the nearest
// of the tile's parts to the pixel's back-projected point. Segmentation stays exact otherwise:
// every other geom belongs to one object, and every geom to one material.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "scenes/forest.hpp"
#include "sim/tessellation.hpp"

namespace sylva::sim {

struct RenderModelConfig {
  TessellationConfig fine{0.05, 6, 16};    // close up (trunks beside an under-canopy flight)
  TessellationConfig coarse{0.25, 4, 8};   // far away
  double tile_m = 10;                      // tiles of merged small objects
};

// A part of a tile geom, with its object.
struct TileMember {
  std::uint32_t object = 0;
  scenes::Part part;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // bounding sphere
  double radius = 0;
};

// The object whose part surface is nearest `p` (world frame), of a non-empty member list.
std::uint32_t NearestMember(const std::vector<TileMember>& members, const Eigen::Vector3d& p);

// Approximate signed distance from `p` to a part's surface (negative inside).
double PartDistance(const scenes::Part& part, const Eigen::Vector3d& p);

constexpr std::uint32_t kTileObject = 0xFFFFFFFFu;

// Level of detail of a render geom.
enum class Lod : std::int8_t { kNone = -1, kFine = 0, kCoarse = 1 };

struct RenderMjcf {
  std::string xml;
  std::vector<std::pair<std::string, std::string>> files;  // virtual files the XML names (terrain)
  std::vector<std::uint32_t> geom_object;    // render geom id -> instance id (geom 0: terrain)
  std::vector<std::uint16_t> geom_material;  // render geom id -> material index
  std::vector<Lod> geom_lod;                 // render geom id -> level of detail
  // render geom id -> the parts of a tile geom (empty for a geom of one object, whose instance
  // is geom_object; a tile geom's geom_object is kTileObject).
  std::vector<std::vector<TileMember>> geom_members;
  std::size_t triangles = 0;                 // over all meshes, both levels
};

// The render model of a forest; `extra_worldbody` is appended inside <worldbody> (the UAV), whose
// geoms come after the forest's.
RenderMjcf BuildRenderMjcf(const scenes::Forest& forest, const std::string& extra_worldbody,
                           const RenderModelConfig& config = {});

}  // namespace sylva::sim
