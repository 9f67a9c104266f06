// The cells of a terrain grid that may be in a ground edge's way at the floor
// (GridTerrainMap::floorObstructed): a known cell can rise more than `max_rise_m` above the floor
// under an edge's point within `radius_m` of it only if it rises that much above the lowest known
// cell of the square window that holds every cell such a point's floor is read from (the point's
// own cell and its gap fill). Those cells are flagged, and a summed-area table of the flags answers
// "any flagged cell in this box?" in O(1), so an edge over open floor is cleared without a scan.
// The window minimum is OpenCV's erosion. Immutable after construction; thread-safe.
#pragma once

#include "marsupial_explorer/common/traversability_grid.h"

#include <cstdint>
#include <vector>

namespace me {

class FloorRiseIndex {
 public:
  /// `gap_cells`: the gap fill radius of the grid's groundHeight, in cells (>= 0).
  FloorRiseIndex(const TraversabilityGrid& grid, int gap_cells, double radius_m, double max_rise_m);

  double radiusM() const { return radius_m_; }
  double maxRiseM() const { return max_rise_m_; }
  /// Whether cell (ix, iy) (inside the grid) may rise above an edge's floor.
  bool flagged(int ix, int iy) const { return flags_[index(ix, iy)] != 0; }
  /// Whether any cell of [x0, x1] × [y0, y1] (inclusive, inside the grid) is flagged.
  bool anyFlagged(int x0, int x1, int y0, int y1) const;
  std::size_t flaggedCount() const { return flagged_count_; }

 private:
  std::size_t index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(size_x_) +
           static_cast<std::size_t>(ix);
  }

  double radius_m_;
  double max_rise_m_;
  int size_x_ = 0;
  int size_y_ = 0;
  std::vector<std::uint8_t> flags_;
  std::vector<std::uint32_t> sat_;  //!< (size_x + 1) × (size_y + 1) summed-area table of flags_
  std::size_t flagged_count_ = 0;
};

}  // namespace me
