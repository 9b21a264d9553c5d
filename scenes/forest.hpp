#pragma once
// The forest: terrain, plants, logs and rocks, each with an instance id, a semantic class and
// materials. Everything downstream (MuJoCo model, Embree scene, top-down picture, ground truth)
// is built from this one description, so they agree by construction.
//
// World frame: x east, y north, z up, metres; the forest spans [-size_x/2, size_x/2] x
// [-size_y/2, size_y/2] around the origin.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sylva::scenes {

enum class SemanticClass : std::uint8_t { kGround = 0, kTrunk, kCanopy, kFuel, kRock, kOther };
constexpr int kNumSemanticClasses = 6;

std::string_view ClassName(SemanticClass c);
std::optional<SemanticClass> ParseClass(std::string_view name);

struct Material {
  std::string name;
  std::array<double, 3> rgb{};  // diffuse albedo, linear, 0..1
  double nir = 0;               // NIR reflectance (~850 nm band of the Survey3W), 0..1
  double lidar_903 = 0;         // LiDAR reflectivity at 903 nm, 0..1 (Lambertian)
};

enum class Shape : std::uint8_t { kCylinder, kCapsule, kEllipsoid };
std::string_view ShapeName(Shape s);
std::optional<Shape> ParseShape(std::string_view name);

// One primitive, in MuJoCo's conventions: `pos` is the centre, the local z axis (`quat`, w x y z)
// is the cylinder/capsule axis. size: cylinder/capsule (radius, half_length, 0) without the
// capsule's caps; ellipsoid (rx, ry, rz) along local axes.
struct Part {
  Shape shape = Shape::kCylinder;
  std::uint16_t material = 0;  // index into Forest::materials
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Quaterniond quat = Eigen::Quaterniond::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};

struct Object {
  std::uint32_t id = 0;  // instance id, unique, > 0 (0 is the terrain)
  SemanticClass cls = SemanticClass::kOther;
  std::string kind;  // "trunk", "crown", "snag", "dead_branches", "shrub", "grass", "log", "rock"
  std::int32_t tree = -1;  // index into Forest::trees for a tree's objects (trunk, crown,
                           // snag, dead_branches), else -1
  std::vector<Part> parts;
};

// A tree's inventory record: what a forester would measure. Used by statistics and as truth.
struct Tree {
  std::uint32_t trunk_id = 0;  // instance id of the trunk object
  std::uint32_t crown_id = 0;  // instance id of the crown object (0 for dead trees)
  std::string species;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // stem base on the terrain (m)
  double dbh_m = 0;                                // diameter at breast height (1.3 m)
  double height_m = 0;
  double crown_base_m = 0;  // height of the lowest live branch above the base
  double crown_radius_m = 0;
  bool dead = false;
};

// Regular heightfield: nx x ny vertices, row-major with rows along y (heights[iy * nx + ix]),
// vertex (ix, iy) at (x0 + ix*dx, y0 + iy*dy). The same layout MuJoCo's hfield uses.
struct Terrain {
  int nx = 0, ny = 0;
  double x0 = 0, y0 = 0, dx = 1, dy = 1;
  std::vector<double> heights;
  std::uint16_t material = 0;

  double Height(double x, double y) const;           // bilinear, clamped at the edges
  Eigen::Vector3d Normal(double x, double y) const;  // unit, from central differences
  double MinHeight() const;
  double MaxHeight() const;
  double size_x() const { return dx * (nx - 1); }
  double size_y() const { return dy * (ny - 1); }
};

struct Forest {
  std::string stand;  // stand type name
  std::uint64_t seed = 0;
  double size_x = 0, size_y = 0;  // m
  Terrain terrain;
  std::vector<Material> materials;
  std::vector<Object> objects;
  std::vector<Tree> trees;

  std::size_t PartCount() const;
  const Object* FindObject(std::uint32_t id) const;  // nullptr when absent (ids are sorted)
  // Material index by name; throws std::out_of_range naming the material when absent.
  std::uint16_t MaterialIndex(std::string_view name) const;
};

// Rotation that takes the local z axis onto `axis` (need not be normalised, must be non-zero).
Eigen::Quaterniond QuatFromZAxis(const Eigen::Vector3d& axis);

// An ellipsoid part with its local axes turned by `yaw` about z.
Part EllipsoidPart(const Eigen::Vector3d& centre, const Eigen::Vector3d& radii, double yaw,
                   std::uint16_t material);

// A cylinder or capsule part from `a` to `b` (axis ends; a capsule's caps extend beyond them).
Part SegmentPart(Shape shape, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
                 std::uint16_t material);

// World-frame axis-aligned bounds of one part (min, max).
std::pair<Eigen::Vector3d, Eigen::Vector3d> PartBounds(const Part& part);

}  // namespace sylva::scenes
