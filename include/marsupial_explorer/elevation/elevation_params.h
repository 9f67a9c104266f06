// The elevation module's parameters by name: one table shared by the node (ROS parameters),
// the offline tool (YAML file + --set overrides) and the tests, so a name means the same
// everywhere. Values; not thread-safe.
#pragma once

#include "marsupial_explorer/elevation/elevation_map.h"
#include "marsupial_explorer/elevation/footprint_query.h"
#include "marsupial_explorer/elevation/terrain_risk.h"

#include <string>

namespace me {

struct ElevationParams {
  ElevationMap::Config map;
  TerrainRisk::Config risk;
  FootprintQuery::Config footprint;
  /// Validates every part; throws ConfigError naming the parameter.
  void validate() const;
};

/// Calls visit(name, double*) or visit(name, bool*) for every parameter.
template <typename Visit>
void forEachParameter(ElevationParams* p, Visit&& visit) {
  ElevationMap::Config& m = p->map;
  visit("resolution_m", &m.resolution_m);
  visit("length_x_m", &m.length_x_m);
  visit("length_y_m", &m.length_y_m);
  visit("min_range_m", &m.min_range_m);
  visit("max_range_m", &m.max_range_m);
  visit("noise_base_m", &m.noise_base_m);
  visit("noise_per_range", &m.noise_per_range);
  visit("min_variance_m2", &m.min_variance_m2);
  visit("mahalanobis_threshold", &m.mahalanobis_threshold);
  visit("gated_variance_inflation_m2", &m.gated_variance_inflation_m2);
  visit("use_height_band", &m.use_height_band);
  visit("band_min_m", &m.band_min_m);
  visit("band_max_m", &m.band_max_m);
  TerrainRisk::Config& r = p->risk;
  visit("plane_window_m", &r.plane_window_m);
  visit("step_window_m", &r.step_window_m);
  visit("min_known_fraction", &r.min_known_fraction);
  visit("min_spread_cells2", &r.min_spread_cells2);
  visit("retry_wider_window", &r.retry_wider_window);
  visit("s_crit_rad", &r.s_crit_rad);
  visit("r_crit_m", &r.r_crit_m);
  visit("h_crit_m", &r.h_crit_m);
  visit("w_s", &r.w_s);
  visit("w_r", &r.w_r);
  visit("w_h", &r.w_h);
  visit("footprint_length_m", &p->footprint.length_m);
  visit("footprint_width_m", &p->footprint.width_m);
}

/// Sets one parameter from text ("0.12", "true"). The paper's symbols s_crit, r_crit, h_crit
/// are accepted for s_crit_rad, r_crit_m, h_crit_m. Throws ConfigError for an unknown name or a
/// value that does not parse. Does not validate the whole set.
void setParameter(ElevationParams* p, const std::string& name, const std::string& value);

/// Reads a flat YAML map of the names above (unknown keys and wrong types throw ConfigError),
/// then validates.
void loadParametersYaml(const std::string& path, ElevationParams* p);

}  // namespace me
