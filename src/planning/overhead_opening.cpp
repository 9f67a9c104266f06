#include "marsupial_explorer/planning/overhead_opening.h"

#include "marsupial_explorer/common/config_check.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace me {

void OverheadOpeningConfig::validate() const {
  check(ring_inner_m, GT, 0.0, "ring_inner_m");
  check(ring_outer_m, GE, ring_inner_m, "ring_outer_m");
  check(ring_directions, GE, 3, "ring_directions");
  check(min_ceiling_columns, GE, 1, "min_ceiling_columns");
  if (!(min_ceiling_fraction > 0.0 && min_ceiling_fraction <= 1.0)) {
    throw ConfigError("min_ceiling_fraction", "must be in (0, 1]");
  }
  check(min_rise_m, GT, 0.0, "min_rise_m");
  check(max_height_m, GT, 0.0, "max_height_m");
  check(max_gap_m, GE, 0.0, "max_gap_m");
}

std::optional<OverheadOpening> overheadOpening(const Vec3d& node, const VolumetricMap& volume,
                                               const OverheadOpeningConfig& config) {
  if (!config.enabled || !node.allFinite()) return std::nullopt;
  const double top = node.z() + config.max_height_m;
  const std::optional<ColumnRun> own = volume.columnAbove(node, top, config.max_gap_m);
  if (!own) return std::nullopt;
  // Every ring ceiling ends a run of air that starts at the node's height, so it lies above the
  // node: air that ends within min_rise_m of the node cannot rise min_rise_m above their median.
  // Most nodes stand under a ceiling; this spares them the rings' columns.
  if (!(own->free_top_m >= node.z() + config.min_rise_m)) return std::nullopt;
  OverheadOpening out;
  out.air_top_m = own->free_top_m;
  std::vector<double> ceilings;
  const double radii[2] = {config.ring_inner_m, config.ring_outer_m};
  const int rings = config.ring_outer_m > config.ring_inner_m ? 2 : 1;
  for (int ring = 0; ring < rings; ++ring) {
    for (int k = 0; k < config.ring_directions; ++k) {
      const double a = 2.0 * M_PI * k / config.ring_directions;
      const Vec3d p = node + radii[ring] * Vec3d(std::cos(a), std::sin(a), 0.0);
      const std::optional<ColumnRun> run = volume.columnAbove(p, top, config.max_gap_m);
      if (!run) continue;  // rock, or air the map has not observed
      ++out.air_columns;
      if (run->ceiling_m) ceilings.push_back(*run->ceiling_m);
    }
  }
  out.ceiling_columns = static_cast<int>(ceilings.size());
  if (out.ceiling_columns < config.min_ceiling_columns ||
      out.ceiling_columns < config.min_ceiling_fraction * out.air_columns) {
    return std::nullopt;
  }
  const auto mid = ceilings.begin() + static_cast<std::ptrdiff_t>(ceilings.size() / 2);
  std::nth_element(ceilings.begin(), mid, ceilings.end());
  out.ceiling_m = *mid;
  if (!(out.air_top_m >= out.ceiling_m + config.min_rise_m)) return std::nullopt;
  return out;
}

}  // namespace me
