// The planner's terrain map M^G over a TraversabilityGrid (the elevation_mapping_node's output, a
// 2.5D single-level grid): ground height from the elevation layer, T^g under a footprint by the
// elevation module's scanline FootprintQuery. Const calls are thread-safe.
#pragma once

#include "marsupial_explorer/common/traversability_grid.h"
#include "marsupial_explorer/elevation/footprint_query.h"
#include "marsupial_explorer/planning/floor_rise_index.h"
#include "marsupial_explorer/planning/map_interfaces.h"

#include <memory>
#include <mutex>
#include <optional>
#include <utility>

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
  bool covers(double x, double y) const override { return cellOf(x, y).has_value(); }
  FootprintStats geometricFootprint(const PlanarPose& pose, double length_m,
                                    double width_m) const override;
  /// The known cells whose centres lie within the radius of the segment's projection: a cell
  /// counts when it rises above the floor under its nearest point (groundHeight there; where
  /// that is unknown, e.g. over a pit, the cell is not counted) and T^g of that point's cell is
  /// not below c.min_trav (unknown T^g counts as drivable). Only the cells a FloorRiseIndex flags
  /// are looked at; the index is built at the first call for c's radius and rise (and again if
  /// they change).
  bool floorObstructed(const Vec3d& a, const Vec3d& b, const FloorClearance& c,
                       bool leaving_a) const override;
  const TraversabilityGrid& grid() const { return grid_; }

 private:
  /// The cell (ix, iy) containing (x, y); nullopt outside the grid (or for NaN).
  std::optional<std::pair<int, int>> cellOf(double x, double y) const;
  std::shared_ptr<const FloorRiseIndex> floorIndex(const FloorClearance& c) const;

  TraversabilityGrid grid_;
  FootprintQuery query_;
  int gap_cells_ = 0;
  mutable std::mutex floor_mutex_;  //!< guards floor_index_
  mutable std::shared_ptr<const FloorRiseIndex> floor_index_;
};

}  // namespace me
