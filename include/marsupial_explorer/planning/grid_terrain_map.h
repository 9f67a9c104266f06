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
  explicit GridTerrainMap(TraversabilityGrid grid);

  /// The cell's elevation; nullopt outside the grid or where unknown. A 2.5D grid has one level,
  /// so `z_hint` is not used.
  std::optional<double> groundHeight(double x, double y, double z_hint) const override;
  FootprintStats geometricFootprint(const PlanarPose& pose, double length_m,
                                    double width_m) const override;
  const TraversabilityGrid& grid() const { return grid_; }

 private:
  TraversabilityGrid grid_;
  FootprintQuery query_;
};

}  // namespace me
