#include "scenes/generator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "random/rng.hpp"
#include "scenes/materials.hpp"
#include "scenes/terrain_generator.hpp"
#include "scenes/tree_builder.hpp"

namespace sylva::scenes {
namespace {

// Uniform grid over the plane for hard-core distance checks between stems.
class StemGrid {
 public:
  explicit StemGrid(double cell) : cell_(cell) {}
  bool Free(const Eigen::Vector2d& p, double min_dist) const {
    const int cx = Cell(p.x()), cy = Cell(p.y());
    const int reach = static_cast<int>(std::ceil(min_dist / cell_));
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        auto it = cells_.find(Key(cx + dx, cy + dy));
        if (it == cells_.end()) continue;
        for (const auto& q : it->second) {
          if ((q - p).squaredNorm() < min_dist * min_dist) return false;
        }
      }
    }
    return true;
  }
  void Add(const Eigen::Vector2d& p) { cells_[Key(Cell(p.x()), Cell(p.y()))].push_back(p); }

 private:
  int Cell(double v) const { return static_cast<int>(std::floor(v / cell_)); }
  static std::int64_t Key(int x, int y) {
    return (static_cast<std::int64_t>(x) << 32) ^ (y & 0xffffffffll);
  }
  double cell_;
  std::unordered_map<std::int64_t, std::vector<Eigen::Vector2d>> cells_;
};

struct Area {
  double x_min, x_max, y_min, y_max;
  double Ha() const { return (x_max - x_min) * (y_max - y_min) / 1e4; }
  Eigen::Vector2d Sample(random::Rng* rng) const {
    return {rng->Uniform(x_min, x_max), rng->Uniform(y_min, y_max)};
  }
  bool Contains(const Eigen::Vector2d& p) const {
    return p.x() >= x_min && p.x() <= x_max && p.y() >= y_min && p.y() <= y_max;
  }
};

int CountFor(double per_ha, double ha) { return static_cast<int>(std::lround(per_ha * ha)); }

std::vector<Eigen::Vector2d> RandomStems(const StandConfig& c, const Area& a, random::Rng* rng) {
  const int n = CountFor(c.stems_per_ha, a.Ha());
  StemGrid grid(std::max(c.min_spacing_m, 0.5));
  std::vector<Eigen::Vector2d> stems;
  for (long tries = 0; static_cast<int>(stems.size()) < n && tries < 200L * n + 1000; ++tries) {
    const Eigen::Vector2d p = a.Sample(rng);
    if (!grid.Free(p, c.min_spacing_m)) continue;
    grid.Add(p);
    stems.push_back(p);
  }
  return stems;
}

std::vector<Eigen::Vector2d> RowStems(const StandConfig& c, const Area& a, random::Rng* rng) {
  const double th = c.row_angle_deg * M_PI / 180.0;
  const Eigen::Vector2d along(std::cos(th), std::sin(th)), across(-std::sin(th), std::cos(th));
  const Eigen::Vector2d centre(0.5 * (a.x_min + a.x_max), 0.5 * (a.y_min + a.y_max));
  const double reach = std::hypot(a.x_max - a.x_min, a.y_max - a.y_min);
  std::vector<Eigen::Vector2d> stems;
  for (double v = -reach; v <= reach; v += c.row_spacing_m) {
    for (double u = -reach; u <= reach; u += c.tree_spacing_m) {
      const Eigen::Vector2d p =
          centre + u * along + v * across +
          Eigen::Vector2d(rng->Normal(0, c.row_jitter_m), rng->Normal(0, c.row_jitter_m));
      const bool missing = rng->Bernoulli(c.missing_fraction);
      if (a.Contains(p) && !missing) stems.push_back(p);
    }
  }
  return stems;
}

const Species& PickSpecies(const std::vector<Species>& species, const std::vector<double>& cdf,
                           random::Rng* rng) {
  const double u = rng->Uniform();
  for (std::size_t i = 0; i < cdf.size(); ++i) {
    if (u < cdf[i]) return species[i];
  }
  return species.back();
}

void AddObject(Object o, std::uint32_t* next_id, Forest* f) {
  o.id = (*next_id)++;
  f->objects.push_back(std::move(o));
}

// True when p is at least `clearance` from every stem centre (clearances exceed stem radii).
bool ClearOfStems(const StemGrid& grid, const Eigen::Vector2d& p, double clearance) {
  return grid.Free(p, clearance);
}

void AddUnderstory(const StandConfig& c, const Area& stand, const Area& open, const StemGrid& stems,
                   random::Rng rng, std::uint32_t* next_id, Forest* f) {
  const Terrain& t = f->terrain;
  const std::uint16_t shrub = f->MaterialIndex("shrub"), grass = f->MaterialIndex("grass");
  const std::uint16_t rock = f->MaterialIndex("rock");
  const std::uint16_t log_mat =
      f->MaterialIndex(c.ground_material == "ash" ? "charred_wood" : "dead_wood");
  auto place = [&](const Area& a, double clearance) {
    for (int i = 0; i < 100; ++i) {
      const Eigen::Vector2d p = a.Sample(&rng);
      if (ClearOfStems(stems, p, clearance)) return p;
    }
    return a.Sample(&rng);
  };
  auto shrubs = [&](const Area& a, int n) {
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d p = place(a, 1.0);
      const double h = rng.Uniform(0.6, c.shrub_height_max_m), r = rng.Uniform(0.4, 1.0);
      Object o{0, SemanticClass::kFuel, "shrub", -1, {}};
      const int k = rng.UniformInt(3, 5);
      for (int j = 0; j < k; ++j) {
        const Eigen::Vector2d q =
            p + Eigen::Vector2d(rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5)) * r;
        const Eigen::Vector3d radii(rng.Uniform(0.5, 0.8) * r, rng.Uniform(0.5, 0.8) * r,
                                    rng.Uniform(0.35, 0.5) * h);
        const double z = t.Height(q.x(), q.y()) + radii.z() * rng.Uniform(0.7, 1.0);
        o.parts.push_back(EllipsoidPart({q.x(), q.y(), z}, radii, rng.Uniform(0, M_PI), shrub));
      }
      AddObject(std::move(o), next_id, f);
    }
  };
  auto tufts = [&](const Area& a, int n) {
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d p = place(a, 0.5);
      const double r = rng.Uniform(0.12, 0.3), rz = rng.Uniform(0.1, 0.3);
      Object o{0, SemanticClass::kFuel, "grass", -1, {}};
      o.parts.push_back(
          EllipsoidPart({p.x(), p.y(), t.Height(p.x(), p.y()) + 0.5 * rz}, {r, r, rz}, 0, grass));
      AddObject(std::move(o), next_id, f);
    }
  };
  auto logs = [&](const Area& a, int n) {
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d p = place(a, 1.0);
      const double len = rng.Uniform(2.0, 8.0), r = rng.Uniform(0.08, 0.25),
                   az = rng.Uniform(0, M_PI);
      const Eigen::Vector2d d(std::cos(az), std::sin(az));
      const Eigen::Vector2d p1 = p - 0.5 * len * d, p2 = p + 0.5 * len * d;
      const Eigen::Vector3d a3(p1.x(), p1.y(), t.Height(p1.x(), p1.y()) + r);
      const Eigen::Vector3d b3(p2.x(), p2.y(), t.Height(p2.x(), p2.y()) + r);
      Object o{
          0, SemanticClass::kFuel, "log", -1, {SegmentPart(Shape::kCapsule, a3, b3, r, log_mat)}};
      AddObject(std::move(o), next_id, f);
    }
  };
  auto rocks = [&](const Area& a, int n) {
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d p = place(a, 0.8);
      const double r = rng.Uniform(0.2, 0.7);
      const Eigen::Vector3d radii(r, r * rng.Uniform(0.6, 1.0), r * rng.Uniform(0.4, 0.7));
      const Eigen::Vector3d c3(p.x(), p.y(), t.Height(p.x(), p.y()) + 0.3 * radii.z());
      Object o{0,
               SemanticClass::kRock,
               "rock",
               -1,
               {EllipsoidPart(c3, radii, rng.Uniform(0, M_PI), rock)}};
      AddObject(std::move(o), next_id, f);
    }
  };
  shrubs(stand, CountFor(c.shrubs_per_ha, stand.Ha()));
  tufts(stand, CountFor(c.grass_tufts_per_ha, stand.Ha()));
  logs(stand, CountFor(c.logs_per_ha, stand.Ha()));
  rocks(stand, CountFor(c.rocks_per_ha, stand.Ha()));
  if (open.Ha() > 0) {
    shrubs(open, CountFor(0.2 * c.shrubs_per_ha, open.Ha()));
    tufts(open, CountFor(c.open_grass_tufts_per_ha, open.Ha()));
    rocks(open, CountFor(c.rocks_per_ha, open.Ha()));
  }
}

}  // namespace

std::string ValidateStand(const StandConfig& c) {
  auto bad = [](const char* field, const char* rule) { return std::string(field) + ": " + rule; };
  if (c.layout == Layout::kRandom && !(c.stems_per_ha >= 0 && c.stems_per_ha <= 5000))
    return bad("stems_per_ha", "must be in [0, 5000]");
  if (c.species.empty()) return bad("species", "needs at least one species");
  for (const auto& s : c.species) {
    try {
      SpeciesTemplate(s.species);
    } catch (const std::invalid_argument& e) {
      return std::string("species: ") + e.what();
    }
    if (!(s.fraction > 0)) return bad("species.fraction", "must be > 0");
  }
  if (!(c.dbh_min_cm > 0 && c.dbh_min_cm < c.dbh_max_cm))
    return bad("dbh_min_cm", "must be in (0, dbh_max_cm)");
  if (!(c.dbh_mean_cm >= c.dbh_min_cm && c.dbh_mean_cm <= c.dbh_max_cm))
    return bad("dbh_mean_cm", "must be in [dbh_min_cm, dbh_max_cm]");
  if (!(c.dbh_sd_cm >= 0)) return bad("dbh_sd_cm", "must be >= 0");
  if (!(c.dead_fraction >= 0 && c.dead_fraction <= 1))
    return bad("dead_fraction", "must be in [0, 1]");
  if (!(c.min_spacing_m >= 0.3 && c.min_spacing_m <= 50))
    return bad("min_spacing_m", "must be in [0.3, 50]");
  if (!(c.row_spacing_m >= 1 && c.row_spacing_m <= 50))
    return bad("row_spacing_m", "must be in [1, 50]");
  if (!(c.tree_spacing_m >= 0.5 && c.tree_spacing_m <= 50))
    return bad("tree_spacing_m", "must be in [0.5, 50]");
  if (!(c.row_jitter_m >= 0 && c.row_jitter_m <= 5))
    return bad("row_jitter_m", "must be in [0, 5]");
  // Random sequential placement jams at ~55 % of the plane covered by discs of the spacing.
  const double jam_per_ha = 0.55 / (M_PI * c.min_spacing_m * c.min_spacing_m / 4) * 1e4;
  if (c.layout == Layout::kRandom && c.stems_per_ha > 0.9 * jam_per_ha)
    return bad("stems_per_ha",
               "cannot be placed at min_spacing_m; lower it or the spacing (at most 90 % of the "
               "jamming density)");
  if (!(c.missing_fraction >= 0 && c.missing_fraction < 1))
    return bad("missing_fraction", "must be in [0, 1)");
  if (!(c.stand_fraction > 0 && c.stand_fraction <= 1))
    return bad("stand_fraction", "must be in (0, 1]");
  const std::pair<const char*, double> densities[] = {
      {"shrubs_per_ha", c.shrubs_per_ha},
      {"grass_tufts_per_ha", c.grass_tufts_per_ha},
      {"logs_per_ha", c.logs_per_ha},
      {"rocks_per_ha", c.rocks_per_ha},
      {"open_grass_tufts_per_ha", c.open_grass_tufts_per_ha}};
  for (const auto& [name, v] : densities)
    if (!(v >= 0 && v <= 20000)) return bad(name, "must be in [0, 20000]");
  if (!(c.shrub_height_max_m >= 0.7 && c.shrub_height_max_m <= 5))
    return bad("shrub_height_max_m", "must be in [0.7, 5]");
  if (!(c.slope_pct >= 0 && c.slope_pct <= 60)) return bad("slope_pct", "must be in [0, 60]");
  if (!(c.relief_m >= 0 && c.relief_m <= 30)) return bad("relief_m", "must be in [0, 30]");
  if (!(c.relief_wavelength_m >= 5)) return bad("relief_wavelength_m", "must be >= 5");
  if (!(c.terrain_resolution_m >= 0.25 && c.terrain_resolution_m <= 10))
    return bad("terrain_resolution_m", "must be in [0.25, 10]");
  const auto& mats = MaterialLibrary();
  if (std::none_of(mats.begin(), mats.end(),
                   [&](const Material& m) { return m.name == c.ground_material; }))
    return bad("ground_material", "must name a material of the library");
  return {};
}

Forest GenerateForest(const StandConfig& c, double size_x, double size_y, std::uint64_t seed) {
  if (std::string err = ValidateStand(c); !err.empty()) throw std::invalid_argument(err);
  if (!(size_x >= 10 && size_y >= 10 && size_x <= 2000 && size_y <= 2000))
    throw std::invalid_argument("size: each side must be in [10, 2000] m");
  Forest f;
  f.stand = c.type;
  f.seed = seed;
  f.size_x = size_x;
  f.size_y = size_y;
  f.materials = MaterialLibrary();
  const random::Rng root(seed, "scenes.forest");
  f.terrain = GenerateTerrain(c, size_x, size_y, root.Fork("terrain"));
  f.terrain.material = f.MaterialIndex(c.ground_material);

  const double x_split = size_x / 2 - c.stand_fraction * size_x;
  const Area stand{x_split, size_x / 2, -size_y / 2, size_y / 2};
  const Area open{-size_x / 2, x_split, -size_y / 2, size_y / 2};

  random::Rng layout_rng = root.Fork("layout");
  const std::vector<Eigen::Vector2d> stems = c.layout == Layout::kRows
                                                 ? RowStems(c, stand, &layout_rng)
                                                 : RandomStems(c, stand, &layout_rng);

  std::vector<Species> species;
  std::vector<double> cdf;
  double total = 0;
  for (const auto& s : c.species) total += s.fraction;
  double acc = 0;
  for (const auto& s : c.species) {
    species.push_back(SpeciesTemplate(s.species));
    cdf.push_back((acc += s.fraction) / total);
  }

  random::Rng tree_rng = root.Fork("trees");
  std::uint32_t next_id = 1;
  StemGrid grid(2.0);
  for (const Eigen::Vector2d& p : stems) {
    TreeSpec spec;
    spec.species = &PickSpecies(species, cdf, &tree_rng);
    const double dbh_cm =
        tree_rng.TruncatedNormal(c.dbh_mean_cm, c.dbh_sd_cm, c.dbh_min_cm, c.dbh_max_cm);
    spec.dbh_m = dbh_cm / 100.0;
    spec.height_m = std::max(3.0, AllometricHeight(*spec.species, dbh_cm) *
                                      (1.0 + tree_rng.Normal(0, spec.species->height_sd_rel)));
    spec.dead = tree_rng.Bernoulli(c.dead_fraction);
    if (spec.dead) spec.height_m *= tree_rng.Uniform(0.55, 0.95);  // broken tops
    spec.charred = c.ground_material == "ash";
    spec.base = {p.x(), p.y(), f.terrain.Height(p.x(), p.y())};
    BuildTree(spec, &tree_rng, &next_id, &f);
    grid.Add(p);
  }
  AddUnderstory(c, stand, open, grid, root.Fork("understory"), &next_id, &f);
  return f;
}

}  // namespace sylva::scenes
