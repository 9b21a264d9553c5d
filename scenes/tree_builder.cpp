#include "scenes/tree_builder.hpp"

#include <algorithm>
#include <cmath>

namespace sylva::scenes {
namespace {

constexpr double kGolden = 2.399963229728653;  // golden angle (rad)

struct Stem {
  Eigen::Vector3d base, axis;  // axis: unit, leaning slightly
  Eigen::Vector3d At(double h) const { return base + axis * (h / axis.z()); }
};

// Trunk from 0.3 m below the base up to `top_h`, as stacked cylinders of decreasing radius.
Object Trunk(const TreeSpec& t, const Stem& stem, double top_h, std::uint16_t bark) {
  Object o;
  o.cls = SemanticClass::kTrunk;
  o.kind = t.dead ? "snag" : "trunk";
  const int n = std::clamp(static_cast<int>(std::lround(top_h / 2.5)), 3, 8);
  double h0 = -0.3;
  for (int i = 0; i < n; ++i) {
    const double h1 = -0.3 + (top_h + 0.3) * (i + 1) / n;
    const double r = TrunkRadius(*t.species, t.dbh_m, t.height_m, 0.5 * (std::max(h0, 0.0) + h1));
    o.parts.push_back(SegmentPart(Shape::kCylinder, stem.At(h0), stem.At(h1), r, bark));
    h0 = h1;
  }
  return o;
}

void EllipsoidalCrown(const TreeSpec& t, const Stem& stem, double hb, double rc, double trunk_top,
                      std::uint16_t bark, std::uint16_t leaf, random::Rng* rng, Object* crown) {
  const Species& s = *t.species;
  const double half_len = 0.5 * (t.height_m - hb);
  const Eigen::Vector3d centre = stem.At(hb + half_len);
  // The leader: a clump whose top is the tree's height, carried by the stem's continuation.
  const double r_top = 0.8 * s.clump_radius_rel * rc;
  const double rz_top = std::min(0.8 * r_top, 0.45 * half_len + 0.3);
  const Eigen::Vector3d top = stem.At(t.height_m - rz_top);
  crown->parts.push_back(EllipsoidPart(top, {r_top, r_top, rz_top}, rng->Uniform(0, M_PI), leaf));
  crown->parts.push_back(
      SegmentPart(Shape::kCapsule, stem.At(trunk_top), top,
                  std::max(0.025, 0.3 * TrunkRadius(s, t.dbh_m, t.height_m, trunk_top)), bark));
  const int n = rng->UniformInt(s.clumps_min, s.clumps_max) - 1;
  for (int i = 0; i < n; ++i) {
    // Clump centres spread through the envelope, biased outward (foliage is at the surface).
    const double az = i * kGolden + rng->Uniform(-0.3, 0.3);
    const double el = std::asin(rng->Uniform(-0.8, 0.9));
    const double rr = std::sqrt(rng->Uniform(0.35, 1.0)) * 0.62;
    const double r_clump = s.clump_radius_rel * rc * rng->Uniform(0.8, 1.2);
    const double rz_clump = std::min(0.8 * r_clump, 0.45 * half_len + 0.3);
    Eigen::Vector3d c = centre + Eigen::Vector3d(rr * rc * std::cos(el) * std::cos(az),
                                                 rr * rc * std::cos(el) * std::sin(az),
                                                 rr * half_len * std::sin(el));
    c.z() = std::clamp(c.z(), t.base.z() + hb + rz_clump, t.base.z() + t.height_m - rz_clump);
    crown->parts.push_back(EllipsoidPart(c, {r_clump, r_clump * rng->Uniform(0.8, 1.0), rz_clump},
                                         rng->Uniform(0, M_PI), leaf));
    // A branch carries each clump: from the stem, below the clump, out to its centre.
    const double h_fork = std::clamp(c.z() - t.base.z() - 1.2, hb, trunk_top);
    const double r_fork = TrunkRadius(s, t.dbh_m, t.height_m, h_fork);
    crown->parts.push_back(
        SegmentPart(Shape::kCapsule, stem.At(h_fork), c, std::max(0.025, 0.3 * r_fork), bark));
  }
}

void ConicalCrown(const TreeSpec& t, const Stem& stem, double hb, double rc, std::uint16_t bark,
                  std::uint16_t leaf, random::Rng* rng, Object* crown) {
  const Species& s = *t.species;
  const double len = t.height_m - hb;
  auto envelope = [&](double h) { return rc * std::clamp((t.height_m - h) / len, 0.0, 1.0); };
  int k = 0;
  for (double h = hb; h < t.height_m - 1.0; h += s.whorl_spacing_m) {
    for (int b = 0; b < s.branches_per_whorl; ++b, ++k) {
      const double az = k * kGolden + rng->Uniform(-0.2, 0.2);
      const double length = envelope(h) * rng->Uniform(0.8, 1.0) + 0.3;
      const Eigen::Vector3d dir(std::cos(az), std::sin(az), 0.15);
      const Eigen::Vector3d root = stem.At(h);
      const double r = std::max(0.02, 0.2 * TrunkRadius(s, t.dbh_m, t.height_m, h));
      crown->parts.push_back(
          SegmentPart(Shape::kCapsule, root, root + length * dir.normalized(), r, bark));
    }
  }
  // Needle clumps stacked along the cone; the top one is the leader.
  const int n = rng->UniformInt(s.clumps_min, s.clumps_max);
  for (int i = 0; i < n; ++i) {
    const double f = (i + 0.5) / n;
    const double h = hb + f * len;
    const double r_env = std::max(0.35, envelope(h));
    const double r_clump = std::max(0.3, s.clump_radius_rel * 1.6 * r_env);
    const double off = (i + 1 < n) ? rng->Uniform(0.2, 0.55) * r_env : 0.0;
    const double az = i * kGolden;
    Eigen::Vector3d c = stem.At(h) + Eigen::Vector3d(off * std::cos(az), off * std::sin(az), 0);
    const double rz = std::min(r_clump, 0.6 * len / n + 0.3);
    c.z() = std::min(c.z(), t.base.z() + t.height_m - rz);
    crown->parts.push_back(EllipsoidPart(c, {r_clump, r_clump, rz}, rng->Uniform(0, M_PI), leaf));
  }
}

// Dead trees keep a few short bare branches (dead wood: fuel).
Object DeadBranches(const TreeSpec& t, const Stem& stem, double top_h, std::uint16_t wood,
                    random::Rng* rng) {
  Object o;
  o.cls = SemanticClass::kFuel;
  o.kind = "dead_branches";
  const int n = rng->UniformInt(0, 4);
  for (int i = 0; i < n; ++i) {
    const double h = rng->Uniform(0.45, 0.95) * top_h;
    const double az = rng->Uniform(0, 2 * M_PI);
    const Eigen::Vector3d dir(std::cos(az), std::sin(az), rng->Uniform(-0.2, 0.5));
    const Eigen::Vector3d root = stem.At(h);
    const double r = std::max(0.02, 0.25 * TrunkRadius(*t.species, t.dbh_m, t.height_m, h));
    o.parts.push_back(SegmentPart(Shape::kCapsule, root,
                                  root + rng->Uniform(0.6, 2.0) * dir.normalized(), r, wood));
  }
  return o;
}

}  // namespace

double AllometricHeight(const Species& s, double dbh_cm) {
  return 1.3 + s.height_a_m * std::pow(1.0 - std::exp(-s.height_b * dbh_cm), s.height_c);
}

double TrunkRadius(const Species& s, double dbh_m, double height_m, double h) {
  const double r_bh = 0.5 * dbh_m;
  if (h < 1.3) return r_bh * (1.0 + 0.12 * (1.3 - std::max(h, 0.0)) / 1.3);
  const double f = std::clamp((height_m - h) / (height_m - 1.3), 0.0, 1.0);
  return std::max(0.025, r_bh * std::pow(f, s.taper_exponent));
}

void BuildTree(const TreeSpec& t, random::Rng* rng, std::uint32_t* next_id, Forest* forest) {
  const Species& s = *t.species;
  const double lean = rng->Uniform(0, 0.04), lean_az = rng->Uniform(0, 2 * M_PI);
  const Stem stem{
      t.base, Eigen::Vector3d(lean * std::cos(lean_az), lean * std::sin(lean_az), 1).normalized()};

  Tree record;
  record.species = s.name;
  record.base = t.base;
  record.dbh_m = t.dbh_m;
  record.height_m = t.height_m;
  record.dead = t.dead;
  record.crown_radius_m = t.dead ? 0.0 : s.crown_radius_a_m + s.crown_radius_b_m * t.dbh_m * 100;
  record.crown_base_m = t.dead ? t.height_m : t.height_m * (1.0 - s.crown_ratio);
  const int tree_index = static_cast<int>(forest->trees.size());

  const std::uint16_t bark =
      forest->MaterialIndex(t.dead ? (t.charred ? "charred_wood" : "dead_wood") : s.bark_material);
  const double trunk_top = t.dead ? t.height_m
                           : s.crown_shape == CrownShape::kConical
                               ? 0.95 * t.height_m
                               : record.crown_base_m + 0.55 * (t.height_m - record.crown_base_m);
  Object trunk = Trunk(t, stem, trunk_top, bark);
  trunk.id = (*next_id)++;
  trunk.tree = tree_index;
  record.trunk_id = trunk.id;
  forest->objects.push_back(std::move(trunk));

  Object crown;
  if (t.dead) {
    crown = DeadBranches(t, stem, t.height_m, bark, rng);
  } else {
    crown.cls = SemanticClass::kCanopy;
    crown.kind = "crown";
    const std::uint16_t leaf = forest->MaterialIndex(s.foliage_material);
    if (s.crown_shape == CrownShape::kConical) {
      ConicalCrown(t, stem, record.crown_base_m, record.crown_radius_m, bark, leaf, rng, &crown);
    } else {
      EllipsoidalCrown(t, stem, record.crown_base_m, record.crown_radius_m, trunk_top, bark, leaf,
                       rng, &crown);
    }
  }
  if (!crown.parts.empty()) {
    crown.id = (*next_id)++;
    crown.tree = tree_index;
    if (!t.dead) record.crown_id = crown.id;
    forest->objects.push_back(std::move(crown));
  }
  forest->trees.push_back(record);
}

}  // namespace sylva::scenes
