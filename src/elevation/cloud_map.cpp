#include "marsupial_explorer/elevation/cloud_map.h"

#include "marsupial_explorer/common/config_check.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace me {

CloudMap buildMapFromCloud(const std::vector<Vec3f>& points_M, ElevationParams params,
                           const CloudExtent& extent, std::optional<double> band_ground_z_m) {
  const double res = params.map.resolution_m;
  checkInRange(res, 1e-3, 1.0, "resolution_m");
  Vec2d center(extent.center_x_m, extent.center_y_m);
  if (extent.automatic) {
    Vec2d lo = Vec2d::Constant(std::numeric_limits<double>::infinity());
    Vec2d hi = -lo;
    for (const Vec3f& p : points_M) {
      if (!p.allFinite()) continue;
      lo = lo.cwiseMin(p.head<2>().cast<double>());
      hi = hi.cwiseMax(p.head<2>().cast<double>());
    }
    if (!(lo.x() <= hi.x())) throw ConfigError("extent", "is empty: the cloud has no finite point");
    center = 0.5 * (lo + hi);
    // Two cells of margin so that the snapped grid covers the bounds.
    params.map.length_x_m = std::max(3.0 * res, hi.x() - lo.x() + 2.0 * res);
    params.map.length_y_m = std::max(3.0 * res, hi.y() - lo.y() + 2.0 * res);
  } else {
    check(extent.size_m, GT, 0.0, "extent size");
    params.map.length_x_m = std::max(3.0 * res, extent.size_m);
    params.map.length_y_m = params.map.length_x_m;
  }
  params.map.use_height_band = band_ground_z_m.has_value();
  params.validate();
  CloudMap out;
  out.map = std::make_unique<ElevationMap>(params.map);
  out.map->moveTo(center);
  out.stats =
      out.map->integrateMapPoints(points_M.data(), points_M.size(), band_ground_z_m.value_or(0.0));
  TerrainRisk risk(params.risk);
  risk.updateAll(out.map.get());
  out.map->resetChangedRegion();
  return out;
}

}  // namespace me
