// The planner's terrain map M^G over a TraversabilityGrid (the elevation_mapping_node's output, a
// 2.5D single-level grid): ground height from the elevation layer, T^g under a footprint by the
// elevation module's scanline FootprintQuery. Const calls are thread-safe.
#pragma once

#include "marsupial_explorer/common/traversability_grid.h"
#include "marsupial_explorer/elevation/footprint_query.h"
#include "marsupial_explorer/planning/map_interfaces.h"

namespace me {

class GridTerrainMap : public TerrainMap {
 public:
  /// Throws std::invalid_argument when the grid's layers and geometry disagree.
  /// `gap_fill_radius_m`: an unknown cell takes the mean of the known cells within this radius
  /// (a LiDAR's rings leave gaps between them on a fine grid), >= 0.
  explicit GridTerrainMap(TraversabilityGrid grid, double gap_fill_radius_m = 0.2);

  /// The cell's elevation (or its gap fill); nullopt outside the grid or where unknown. A 2.5D
  /// grid has one level, so `z_hint` is not used.
  std::optional<double> groundHeight(double x, double y, double z_hint) const override;
  FootprintStats geometricFootprint(const PlanarPose& pose, double length_m,
                                    double width_m) const override;
  const TraversabilityGrid& grid() const { return grid_; }

 private:
  TraversabilityGrid grid_;
  FootprintQuery query_;
  int gap_cells_ = 0;
};

}  // namespace me
