// The naive reference of TerrainRisk::update(): the same equations, each window summed cell by
// cell. Used by the tests (equal results) and as the benchmark baseline.
#include "marsupial_explorer/elevation/terrain_risk.h"

#include <algorithm>
#include <cmath>

namespace me {

std::size_t updateTerrainRiskNaive(const TerrainRisk& risk, ElevationMap* map,
                                   const CellRegion& changed) {
  const double res = map->resolution();
  const int hp = risk.planeHalfCells(res);
  const int hs = risk.stepHalfCells(res);
  const int hmax = risk.reachCells(res);
  const CellRegion all = map->region();
  const CellRegion out = changed.dilated(hmax).intersected(all);
  const double step_needed = std::max(
      2.0, std::ceil(risk.config().min_known_fraction * (2 * hs + 1) * (2 * hs + 1) - 1e-9));
  for (int gy = out.y_begin; gy < out.y_end; ++gy) {
    for (int gx = out.x_begin; gx < out.x_end; ++gx) {
      TerrainTerms t;
      const float zc = map->at(ElevationMap::kElevation, gx, gy);
      if (!std::isnan(zc)) {
        auto fit = [&](int h) {
          TerrainRisk::Moments m{};
          const CellRegion w = CellRegion{gx - h, gx + h + 1, gy - h, gy + h + 1}.intersected(all);
          for (int y = w.y_begin; y < w.y_end; ++y) {
            for (int x = w.x_begin; x < w.x_end; ++x) {
              const float zf = map->at(ElevationMap::kElevation, x, y);
              if (std::isnan(zf)) continue;
              const double u = x - gx, v = y - gy, z = zf - zc;
              m.n += 1;
              m.x += u;
              m.y += v;
              m.z += z;
              m.xx += u * u;
              m.xy += u * v;
              m.yy += v * v;
              m.xz += u * z;
              m.yz += v * z;
              m.zz += z * z;
            }
          }
          return risk.planeTerms(m, res, (2 * hp + 1) * (2 * hp + 1));  // same count as the base
        };
        t = fit(hp);
        if (std::isnan(t.slope_rad) && risk.config().retry_wider_window) t = fit(2 * hp);
        const CellRegion sw =
            CellRegion{gx - hs, gx + hs + 1, gy - hs, gy + hs + 1}.intersected(all);
        float lo = zc, hi = zc;
        int known = 0;
        for (int y = sw.y_begin; y < sw.y_end; ++y) {
          for (int x = sw.x_begin; x < sw.x_end; ++x) {
            const float z = map->at(ElevationMap::kElevation, x, y);
            if (std::isnan(z)) continue;
            ++known;
            lo = std::min(lo, z);
            hi = std::max(hi, z);
          }
        }
        if (!std::isnan(t.slope_rad) && known >= step_needed) t.step_m = hi - lo;
        risk.combine(&t);
        if (std::isnan(t.traversability)) t = TerrainTerms();
      }
      const std::size_t i = map->storageIndex(gx, gy);
      map->layerData(ElevationMap::kSlope)[i] = t.slope_rad;
      map->layerData(ElevationMap::kRoughness)[i] = t.roughness_m;
      map->layerData(ElevationMap::kStep)[i] = t.step_m;
      map->layerData(ElevationMap::kRisk)[i] = t.risk;
      map->layerData(ElevationMap::kTraversability)[i] = t.traversability;
    }
  }
  return out.cellCount();
}

}  // namespace me
