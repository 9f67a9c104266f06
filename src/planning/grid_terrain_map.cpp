#include "marsupial_explorer/planning/grid_terrain_map.h"

#include <cmath>
#include <stdexcept>

namespace me {

GridTerrainMap::GridTerrainMap(TraversabilityGrid grid)
    : grid_(std::move(grid)), query_(FootprintQuery::Config{}) {
  const std::string error = grid_.validate();
  if (!error.empty()) throw std::invalid_argument("GridTerrainMap: " + error);
}

std::optional<double> GridTerrainMap::groundHeight(double x, double y, double /*z_hint*/) const {
  const GridGeometry& g = grid_.geometry;
  const double fx = std::floor((x - g.origin_m.x()) / g.resolution_m);
  const double fy = std::floor((y - g.origin_m.y()) / g.resolution_m);
  if (!(fx >= 0 && fy >= 0 && fx < g.size_x && fy < g.size_y)) return std::nullopt;
  const float h = grid_.elevation[grid_.index(static_cast<int>(fx), static_cast<int>(fy))];
  if (!std::isfinite(h)) return std::nullopt;
  return grid_.origin_z_m + static_cast<double>(h);
}

FootprintStats GridTerrainMap::geometricFootprint(const PlanarPose& pose, double length_m,
                                                  double width_m) const {
  const Pose2d p{pose.position.x(), pose.position.y(), pose.yaw};
  return query_.query(viewOf(grid_, grid_.traversability), p, length_m, width_m);
}

}  // namespace me
