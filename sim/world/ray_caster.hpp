#pragma once
// The forest as an Embree BVH: ray casts for LiDAR and GNSS lines of sight, and nearest-surface
// queries for flight-plan clearance. The parts are their exact shapes (sim/world/primitives.hpp),
// the terrain its heightfield's triangles (TessellateTerrain). Immutable after construction;
// queries are thread-safe.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "scenes/forest.hpp"

namespace sylva::sim {

struct RayHit {
  bool hit = false;
  double distance = std::numeric_limits<double>::infinity();  // along the unit direction (m)
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();           // unit, facing the ray origin
  std::uint32_t object_id = 0;                                // instance id; 0 = terrain
  std::int32_t part = -1;                                     // global part index; -1 = terrain
};

struct NearestSurface {
  bool found = false;   // something within the query radius
  double distance = 0;  // to the closest point (m)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  std::uint32_t object_id = 0;  // 0 = terrain
};

struct RayCasterStats {
  std::size_t primitives = 0;  // the forest's parts
  std::size_t terrain_triangles = 0;
  double build_seconds = 0;
};

class RayCaster {
 public:
  explicit RayCaster(const scenes::Forest& forest);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // `direction` must be unit length; hits closer than t_min or farther than t_max are ignored.
  RayHit Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min = 0.0,
              double t_max = std::numeric_limits<double>::infinity()) const;

  // True when the segment from `origin` along `direction` is blocked before `t_max`.
  bool Occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                double t_max) const;

  // Batch of rays (n x 3 origins and unit directions); results in `hits` (resized to n). Uses
  // packets of the width Embree runs natively on this CPU (16 with AVX-512, 8 with AVX2, else 4),
  // in which ellipsoids and cylinders are crossed in float SIMD (within 0.2 mm of Cast's doubles
  // at 200 m); `coherent` says that neighbouring rays (in groups of 16) start close together and
  // point almost the same way, as a LiDAR's consecutive firings of one laser do.
  void CastBatch(const std::vector<Eigen::Vector3d>& origins,
                 const std::vector<Eigen::Vector3d>& directions, double t_max,
                 std::vector<RayHit>* hits, bool coherent = false) const;

  // The closest surface point within `radius` of `point` (terrain included).
  NearestSurface Nearest(const Eigen::Vector3d& point, double radius) const;

  const RayCasterStats& stats() const { return stats_; }
  std::uint32_t ObjectOfPart(std::int32_t part) const { return part_object_.at(part); }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::uint32_t> part_object_;  // global part index -> instance id
  RayCasterStats stats_;
};

}  // namespace sylva::sim
