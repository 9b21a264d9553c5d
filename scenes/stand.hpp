#pragma once
// Stand types and species templates: the parameters a forester would use to describe a stand.
// Defaults are set here, next to their declaration; `StandPreset` gives each stand type's values.

#include <string>
#include <string_view>
#include <vector>

namespace sylva::scenes {

enum class CrownShape { kConical, kEllipsoidal };

struct Species {
  std::string name;
  CrownShape crown_shape = CrownShape::kEllipsoidal;
  // Height from DBH, Chapman-Richards: H = 1.3 + a * (1 - exp(-b * dbh_cm))^c (m).
  double height_a_m = 25.0, height_b = 0.04, height_c = 1.2;
  double height_sd_rel = 0.06;    // relative residual of the allometry (1 sigma)
  double crown_ratio = 0.45;      // live crown length / tree height
  double crown_radius_a_m = 0.8;  // crown radius = a + b * dbh_cm (m)
  double crown_radius_b_m = 0.08;
  double taper_exponent = 0.9;          // trunk radius ~ ((H - h) / (H - 1.3))^exponent
  int clumps_min = 7, clumps_max = 12;  // foliage clumps per crown
  double clump_radius_rel = 0.38;       // clump radius / crown radius
  double whorl_spacing_m = 1.2;         // conifers: vertical spacing of branch whorls
  int branches_per_whorl = 3;
  std::string bark_material = "bark_broadleaf";
  std::string foliage_material = "foliage_broadleaf";
};

struct SpeciesShare {
  std::string species;    // a name known to `SpeciesTemplate`
  double fraction = 1.0;  // share of stems; shares are normalised
};

enum class Layout { kRandom, kRows };

struct StandConfig {
  std::string type = "mixed_broadleaf";
  double stems_per_ha = 450;  // live + dead trees per hectare of stand area
  std::vector<SpeciesShare> species = {{"oak", 0.5}, {"chestnut", 0.3}, {"birch", 0.2}};
  double dbh_mean_cm = 28, dbh_sd_cm = 9, dbh_min_cm = 8, dbh_max_cm = 80;
  double dead_fraction = 0.03;  // standing dead trees (snags) among stems
  Layout layout = Layout::kRandom;
  double min_spacing_m = 1.8;      // random layout: hard-core distance between stems
  double row_spacing_m = 4.0;      // rows layout
  double tree_spacing_m = 3.0;     // rows layout: along a row
  double row_jitter_m = 0.25;      // rows layout: planting position error (1 sigma)
  double row_angle_deg = 0;        // rows layout: row direction from +x
  double missing_fraction = 0.08;  // rows layout: planting positions left empty
  double stand_fraction = 1.0;     // share of the area (along +x) covered by the stand
  double shrubs_per_ha = 350, grass_tufts_per_ha = 1200, logs_per_ha = 25, rocks_per_ha = 30;
  double open_grass_tufts_per_ha = 4000;  // in the open part when stand_fraction < 1
  double shrub_height_max_m = 1.8;
  std::string ground_material = "litter";
  // Terrain: a tilted plane plus smooth fractal relief.
  double slope_pct = 6;               // mean slope of the plane, percent
  double relief_m = 2.5;              // amplitude of the relief (m)
  double relief_wavelength_m = 60;    // largest relief wavelength (m)
  double terrain_resolution_m = 1.0;  // heightfield vertex spacing (m)
};

// Names of the built-in stand types, in a stable order.
const std::vector<std::string>& StandTypes();

// The configuration of a built-in stand type; throws std::invalid_argument naming the valid
// types when `type` is unknown.
StandConfig StandPreset(std::string_view type);

// Built-in species template by name; throws std::invalid_argument when unknown.
Species SpeciesTemplate(std::string_view name);
const std::vector<std::string>& SpeciesNames();

}  // namespace sylva::scenes
