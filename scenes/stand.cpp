#include "scenes/stand.hpp"

#include <stdexcept>

namespace sylva::scenes {
namespace {

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

const std::vector<std::string>& StandTypes() {
  static const std::vector<std::string> kTypes = {
      "pine_plantation", "mixed_broadleaf", "dense_understory", "sparse_burned", "clearing_edge"};
  return kTypes;
}

const std::vector<std::string>& SpeciesNames() {
  static const std::vector<std::string> kNames = {"maritime_pine", "eucalyptus", "oak", "chestnut",
                                                  "birch"};
  return kNames;
}

Species SpeciesTemplate(std::string_view name) {
  Species s;
  s.name = std::string(name);
  if (name == "maritime_pine") {  // Pinus pinaster: conical crown in whorls, tall clean bole
    s.crown_shape = CrownShape::kConical;
    s.height_a_m = 26, s.height_b = 0.045, s.height_c = 1.3, s.crown_ratio = 0.38;
    s.crown_radius_a_m = 0.7, s.crown_radius_b_m = 0.06, s.taper_exponent = 1.0;
    s.clumps_min = 6, s.clumps_max = 9, s.clump_radius_rel = 0.45;
    s.whorl_spacing_m = 1.4, s.branches_per_whorl = 3;
    s.bark_material = "bark_pine", s.foliage_material = "foliage_pine";
  } else if (name == "eucalyptus") {  // E. globulus: very tall, narrow high crown
    s.height_a_m = 38, s.height_b = 0.035, s.height_c = 1.1, s.crown_ratio = 0.35;
    s.crown_radius_a_m = 0.8, s.crown_radius_b_m = 0.06, s.taper_exponent = 0.8;
    s.clumps_min = 6, s.clumps_max = 10;
    s.bark_material = "bark_eucalyptus", s.foliage_material = "foliage_eucalyptus";
  } else if (name == "oak") {  // Quercus robur: broad rounded crown
    s.height_a_m = 26, s.height_b = 0.04, s.height_c = 1.2, s.crown_ratio = 0.5;
    s.crown_radius_a_m = 0.9, s.crown_radius_b_m = 0.09;
  } else if (name == "chestnut") {  // Castanea sativa
    s.height_a_m = 24, s.height_b = 0.045, s.height_c = 1.2, s.crown_ratio = 0.5;
    s.crown_radius_a_m = 0.9, s.crown_radius_b_m = 0.085;
  } else if (name == "birch") {  // Betula pendula: slender, narrow crown
    s.height_a_m = 22, s.height_b = 0.06, s.height_c = 1.1, s.crown_ratio = 0.45;
    s.crown_radius_a_m = 0.6, s.crown_radius_b_m = 0.06, s.clump_radius_rel = 0.4;
    s.bark_material = "bark_birch";
  } else {
    throw std::invalid_argument("unknown species '" + std::string(name) +
                                "' (known: " + JoinNames(SpeciesNames()) + ")");
  }
  return s;
}

StandConfig StandPreset(std::string_view type) {
  StandConfig c;  // mixed_broadleaf is the declared default
  c.type = std::string(type);
  if (type == "mixed_broadleaf") {
    return c;
  } else if (type == "pine_plantation") {  // rows: repetitive structure
    c.species = {{"maritime_pine", 1.0}};
    c.layout = Layout::kRows;
    c.row_spacing_m = 4.0, c.tree_spacing_m = 3.0, c.missing_fraction = 0.08;
    c.stems_per_ha = 0;  // set by the row geometry
    c.dbh_mean_cm = 24, c.dbh_sd_cm = 4, c.dbh_min_cm = 10, c.dbh_max_cm = 45;
    c.dead_fraction = 0.01;
    c.shrubs_per_ha = 120, c.grass_tufts_per_ha = 600, c.logs_per_ha = 10, c.rocks_per_ha = 15;
    c.ground_material = "needle_litter";
    c.slope_pct = 4, c.relief_m = 1.5;
  } else if (type == "dense_understory") {  // fuel-heavy
    c.species = {{"oak", 0.4}, {"maritime_pine", 0.4}, {"chestnut", 0.2}};
    c.stems_per_ha = 500;
    c.shrubs_per_ha = 2200, c.grass_tufts_per_ha = 3000, c.logs_per_ha = 60;
    c.shrub_height_max_m = 2.2;
  } else if (type == "sparse_burned") {  // dead standing trees, logs, ash ground
    c.species = {{"maritime_pine", 0.6}, {"eucalyptus", 0.4}};
    c.stems_per_ha = 160, c.dead_fraction = 0.7;
    c.dbh_mean_cm = 26, c.dbh_sd_cm = 8;
    c.shrubs_per_ha = 60, c.grass_tufts_per_ha = 700, c.logs_per_ha = 90, c.rocks_per_ha = 50;
    c.ground_material = "ash";
  } else if (type == "clearing_edge") {  // open ground next to a stand
    c.species = {{"oak", 0.5}, {"maritime_pine", 0.3}, {"birch", 0.2}};
    c.stems_per_ha = 500, c.stand_fraction = 0.5;
    c.shrubs_per_ha = 500, c.open_grass_tufts_per_ha = 5000;
  } else {
    throw std::invalid_argument("unknown stand type '" + std::string(type) +
                                "' (known: " + JoinNames(StandTypes()) + ")");
  }
  return c;
}

}  // namespace sylva::scenes
