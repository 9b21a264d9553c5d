#include "scenes/forest.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sylva::scenes {
namespace {

constexpr std::array<std::string_view, kNumSemanticClasses> kClassNames = {
    "ground", "trunk", "canopy", "fuel", "rock", "other"};
constexpr std::array<std::string_view, 3> kShapeNames = {"cylinder", "capsule", "ellipsoid"};

}  // namespace

std::string_view ClassName(SemanticClass c) { return kClassNames[static_cast<int>(c)]; }

std::optional<SemanticClass> ParseClass(std::string_view name) {
  for (int i = 0; i < kNumSemanticClasses; ++i) {
    if (kClassNames[i] == name) return static_cast<SemanticClass>(i);
  }
  return std::nullopt;
}

std::string_view ShapeName(Shape s) { return kShapeNames[static_cast<int>(s)]; }

std::optional<Shape> ParseShape(std::string_view name) {
  for (int i = 0; i < 3; ++i) {
    if (kShapeNames[i] == name) return static_cast<Shape>(i);
  }
  return std::nullopt;
}

double Terrain::Height(double x, double y) const {
  const double fx = std::clamp((x - x0) / dx, 0.0, static_cast<double>(nx - 1));
  const double fy = std::clamp((y - y0) / dy, 0.0, static_cast<double>(ny - 1));
  const int ix = std::min(static_cast<int>(fx), nx - 2);
  const int iy = std::min(static_cast<int>(fy), ny - 2);
  const double tx = fx - ix, ty = fy - iy;
  const double h00 = heights[iy * nx + ix], h10 = heights[iy * nx + ix + 1];
  const double h01 = heights[(iy + 1) * nx + ix], h11 = heights[(iy + 1) * nx + ix + 1];
  return (1 - ty) * ((1 - tx) * h00 + tx * h10) + ty * ((1 - tx) * h01 + tx * h11);
}

Eigen::Vector3d Terrain::Normal(double x, double y) const {
  const double gx = (Height(x + dx, y) - Height(x - dx, y)) / (2 * dx);
  const double gy = (Height(x, y + dy) - Height(x, y - dy)) / (2 * dy);
  return Eigen::Vector3d(-gx, -gy, 1.0).normalized();
}

double Terrain::MinHeight() const { return *std::min_element(heights.begin(), heights.end()); }
double Terrain::MaxHeight() const { return *std::max_element(heights.begin(), heights.end()); }

std::size_t Forest::PartCount() const {
  std::size_t n = 0;
  for (const auto& o : objects) n += o.parts.size();
  return n;
}

const Object* Forest::FindObject(std::uint32_t id) const {
  auto it = std::lower_bound(objects.begin(), objects.end(), id,
                             [](const Object& o, std::uint32_t v) { return o.id < v; });
  return (it != objects.end() && it->id == id) ? &*it : nullptr;
}

std::uint16_t Forest::MaterialIndex(std::string_view name) const {
  for (std::size_t i = 0; i < materials.size(); ++i) {
    if (materials[i].name == name) return static_cast<std::uint16_t>(i);
  }
  throw std::out_of_range("no material named '" + std::string(name) + "'");
}

Eigen::Quaterniond QuatFromZAxis(const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized());
}

Part EllipsoidPart(const Eigen::Vector3d& centre, const Eigen::Vector3d& radii, double yaw,
                   std::uint16_t material) {
  Part p;
  p.shape = Shape::kEllipsoid;
  p.material = material;
  p.pos = centre;
  p.quat = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  p.size = radii;
  return p;
}

Part SegmentPart(Shape shape, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
                 std::uint16_t material) {
  Part p;
  p.shape = shape;
  p.material = material;
  p.pos = 0.5 * (a + b);
  p.quat = QuatFromZAxis(b - a);
  p.size = {radius, 0.5 * (b - a).norm(), 0.0};
  return p;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> PartBounds(const Part& part) {
  const Eigen::Matrix3d R = part.quat.toRotationMatrix();
  Eigen::Vector3d half;
  if (part.shape == Shape::kEllipsoid) {
    // Exact AABB of a rotated ellipsoid: half extent_i = || row_i(R) .* radii ||.
    for (int i = 0; i < 3; ++i) half[i] = (R.row(i).transpose().cwiseProduct(part.size)).norm();
  } else {
    const double r = part.size[0];
    const double h = part.size[1] + (part.shape == Shape::kCapsule ? r : 0.0);
    const Eigen::Vector3d a = R.col(2);
    for (int i = 0; i < 3; ++i) {
      half[i] = std::abs(a[i]) * h + r * std::sqrt(std::max(0.0, 1.0 - a[i] * a[i]));
      if (part.shape == Shape::kCapsule) half[i] = std::abs(a[i]) * part.size[1] + r;
    }
  }
  return {part.pos - half, part.pos + half};
}

}  // namespace sylva::scenes
