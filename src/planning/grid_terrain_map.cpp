#include "marsupial_explorer/planning/grid_terrain_map.h"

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

std::optional<double> GridTerrainMap::groundHeight(double x, double y, double /*z_hint*/) const {
  const GridGeometry& g = grid_.geometry;
  const double fx = std::floor((x - g.origin_m.x()) / g.resolution_m);
  const double fy = std::floor((y - g.origin_m.y()) / g.resolution_m);
  if (!(fx >= 0 && fy >= 0 && fx < g.size_x && fy < g.size_y)) return std::nullopt;
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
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

}  // namespace me
