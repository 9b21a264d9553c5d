#pragma once
// The MuJoCo model the cameras render, tessellated for the image rather than for the LiDAR. A CPU
// renderer (llvmpipe) pays about 20 microseconds per drawn geom and 50 nanoseconds per triangle,
// so the draws are what to save. Every surface comes at two levels of detail, fine and coarse,
// and twice over:
// - for the colour pass, merged per tile (tile_m square) and material: a few draws per tile;
// - for the Truth pass (segment ids), one geom per object with all its materials: the segment id
//   of a pixel is then its object, exactly.
// Both are the same triangles, so the Truth pass sees what the colour pass drew. The tile is also
// the level-of-detail group: the camera picks fine or coarse per tile, for both passes alike.
// Small objects (fuel: shrubs, grass, logs; rocks) are many and small, so both passes draw them
// merged per tile and material; a pixel on such a geom gets its instance from the nearest of the
// tile's parts to the pixel's back-projected point.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "scenes/forest.hpp"
#include "sim/tessellation.hpp"

namespace sylva::sim {

struct RenderModelConfig {
  // Levels of detail, finest first (close up: trunks beside an under-canopy flight). Each surface
  // is tessellated at every level; the camera draws the coarsest whose chord error projects to at
  // most CameraConfig::lod_pixel_error pixels.
  std::vector<TessellationConfig> levels{{0.05, 6, 16}, {0.12, 5, 12}, {0.25, 4, 8}, {0.5, 3, 6}};
  double tile_m = 10;                      // tiles: merged colour geoms, level-of-detail groups
  std::string Validate() const;            // empty when valid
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

constexpr std::uint32_t kTileObject = 0xFFFFFFFFu;   // a geom of several objects
constexpr std::uint16_t kMixedMaterial = 0xFFFFu;    // a Truth geom of several materials

// The camera passes that draw a render geom (bits).
enum RenderPass : std::uint8_t { kColourPass = 1, kTruthPass = 2, kBothPasses = 3 };

struct RenderGeom {
  std::uint32_t object = 0;      // instance id; kTileObject: parts of several objects
  std::uint16_t material = 0;    // material index; kMixedMaterial: several
  int lod = -1;                  // level of detail (0: finest); -1: drawn at every distance
  int group = -1;                // level-of-detail group (its tile); -1: none (the terrain)
  std::uint8_t passes = kBothPasses;
  // The parts of a small-object tile, for its Truth (empty for every other geom).
  std::vector<TileMember> members;
};

// A level-of-detail group's bounding box.
struct LodGroup {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  double Distance(const Eigen::Vector3d& p) const { return (p.cwiseMax(lo).cwiseMin(hi) - p).norm(); }
};

struct RenderMjcf {
  std::string xml;
  std::vector<std::pair<std::string, std::string>> files;  // virtual files the XML names (terrain)
  std::vector<RenderGeom> geoms;     // render geom id -> what it is (geom 0: the terrain)
  std::vector<LodGroup> groups;
  std::size_t triangles = 0;         // over all meshes, all levels and both passes
};

// The render model of a forest; `extra_worldbody` is appended inside <worldbody> (the UAV), whose
// geoms come after the forest's.
RenderMjcf BuildRenderMjcf(const scenes::Forest& forest, const std::string& extra_worldbody,
                           const RenderModelConfig& config = {});

}  // namespace sylva::sim
