#include "marsupial_explorer/planning/grid_terrain_map.h"

#include "marsupial_explorer/common/segment_geometry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace me {

GridTerrainMap::GridTerrainMap(TraversabilityGrid grid, double gap_fill_radius_m)
    : grid_(std::move(grid)), query_(FootprintQuery::Config{}) {
  const std::string error = grid_.validate();
  if (!error.empty()) throw std::invalid_argument("GridTerrainMap: " + error);
  if (!(gap_fill_radius_m >= 0.0) || !std::isfinite(gap_fill_radius_m)) {
    throw std::invalid_argument("GridTerrainMap: gap_fill_radius_m must be finite and >= 0");
  }
  gap_cells_ = static_cast<int>(std::floor(gap_fill_radius_m / grid_.geometry.resolution_m));
}

std::optional<std::pair<int, int>> GridTerrainMap::cellOf(double x, double y) const {
  const GridGeometry& g = grid_.geometry;
  const double fx = std::floor((x - g.origin_m.x()) / g.resolution_m);
  const double fy = std::floor((y - g.origin_m.y()) / g.resolution_m);
  if (!(fx >= 0 && fy >= 0 && fx < g.size_x && fy < g.size_y)) return std::nullopt;
  return std::make_pair(static_cast<int>(fx), static_cast<int>(fy));
}

std::optional<double> GridTerrainMap::groundHeight(double x, double y, double /*z_hint*/) const {
  const GridGeometry& g = grid_.geometry;
  const auto cell = cellOf(x, y);
  if (!cell) return std::nullopt;
  const auto [ix, iy] = *cell;
  const float h = grid_.elevation[grid_.index(ix, iy)];
  if (std::isfinite(h)) return grid_.origin_z_m + static_cast<double>(h);
  double sum = 0.0;
  int known = 0;
  const int r = gap_cells_;
  for (int y = std::max(0, iy - r); y <= std::min(g.size_y - 1, iy + r); ++y) {
    for (int x = std::max(0, ix - r); x <= std::min(g.size_x - 1, ix + r); ++x) {
      if ((x - ix) * (x - ix) + (y - iy) * (y - iy) > r * r) continue;
      const float e = grid_.elevation[grid_.index(x, y)];
      if (std::isfinite(e)) sum += e, ++known;
    }
  }
  if (known == 0) return std::nullopt;
  return grid_.origin_z_m + sum / known;
}

FootprintStats GridTerrainMap::geometricFootprint(const PlanarPose& pose, double length_m,
                                                  double width_m) const {
  const Pose2d p{pose.position.x(), pose.position.y(), pose.yaw};
  return query_.query(viewOf(grid_, grid_.traversability), p, length_m, width_m);
}

std::shared_ptr<const FloorRiseIndex> GridTerrainMap::floorIndex(const FloorClearance& c) const {
  const std::lock_guard<std::mutex> lock(floor_mutex_);
  if (!floor_index_ || floor_index_->radiusM() != c.radius_m ||
      floor_index_->maxRiseM() != c.max_rise_m) {
    floor_index_ =
        std::make_shared<const FloorRiseIndex>(grid_, gap_cells_, c.radius_m, c.max_rise_m);
  }
  return floor_index_;
}

bool GridTerrainMap::floorObstructed(const Vec3d& a, const Vec3d& b, const FloorClearance& c,
                                     bool leaving_a) const {
  const GridGeometry& g = grid_.geometry;
  if (!a.allFinite() || !b.allFinite() || !(c.radius_m > 0.0)) return false;
  // The cells of the segment's bounding box grown by the radius, clipped to the grid.
  const auto cellRange = [&](double lo, double hi, double origin, int size) {
    const double first = std::floor((lo - c.radius_m - origin) / g.resolution_m);
    const double last = std::floor((hi + c.radius_m - origin) / g.resolution_m);
    return std::make_pair(static_cast<int>(std::max(first, 0.0)),
                          static_cast<int>(std::min(last, size - 1.0)));
  };
  const auto [x0, x1] =
      cellRange(std::min(a.x(), b.x()), std::max(a.x(), b.x()), g.origin_m.x(), g.size_x);
  const auto [y0, y1] =
      cellRange(std::min(a.y(), b.y()), std::max(a.y(), b.y()), g.origin_m.y(), g.size_y);
  if (x0 > x1 || y0 > y1) return false;  // off the grid
  const std::shared_ptr<const FloorRiseIndex> index = floorIndex(c);
  if (!index->anyFlagged(x0, x1, y0, y1)) return false;  // open floor: nothing can rise enough

  const Vec2d a2 = a.head<2>(), b2 = b.head<2>();
  const double r2 = c.radius_m * c.radius_m;
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      if (!index->flagged(ix, iy)) continue;
      const Vec2d cell = g.cellCenter(ix, iy);
      const Vec2d nearest = closestOnSegment(cell, a2, b2);
      const double dist2 = (cell - nearest).squaredNorm();
      if (dist2 > r2) continue;
      // A robot by the rock leaves it: the segment never comes closer to the cell than a does.
      if (leaving_a && (cell - a2).squaredNorm() <= r2 + 1e-12 &&
          dist2 >= (cell - a2).squaredNorm() - 1e-12) {
        continue;
      }
      // The floor under the nearest point is what the cell rises above.
      const std::optional<double> under = groundHeight(nearest.x(), nearest.y(), 0.0);
      const double e = grid_.origin_z_m + grid_.elevation[grid_.index(ix, iy)];
      if (!under || e - *under <= c.max_rise_m) continue;
      const auto under_cell = cellOf(nearest.x(), nearest.y());  // inside: *under is known
      const float trav = grid_.traversability[grid_.index(under_cell->first, under_cell->second)];
      if (std::isfinite(trav) && trav < c.min_trav) continue;  // a barrier on the edge itself
      return true;
    }
  }
  return false;
}

}  // namespace me
