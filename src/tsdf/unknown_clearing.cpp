#include "marsupial_explorer/tsdf/unknown_clearing.h"

#include "marsupial_explorer/common/config_check.h"

#include <cmath>
#include <stdexcept>

namespace me {

void UnknownClearingConfig::validate() const {
  check(radius_m, GE, 0.0, "clear_unknown/radius_m");
  check(z_max_m, GT, z_min_m, "clear_unknown/z_max_m");
}

std::size_t clearUnknownAroundBase(Layer* layer, const Vec3d& base_W,
                                   const UnknownClearingConfig& config, float min_weight,
                                   float free_distance_m) {
  if (!config.enabled()) return 0;
  if (!base_W.allFinite()) throw std::invalid_argument("clearUnknownAroundBase: non-finite base");
  const double r2 = config.radius_m * config.radius_m;
  const Vec3d lo = base_W + Vec3d(-config.radius_m, -config.radius_m, config.z_min_m);
  const Vec3d hi = base_W + Vec3d(config.radius_m, config.radius_m, config.z_max_m);
  const Vec3i g_lo = layer->voxelIndex(lo), g_hi = layer->voxelIndex(hi);
  std::size_t cleared = 0;
  for (int x = g_lo.x(); x <= g_hi.x(); ++x) {
    for (int y = g_lo.y(); y <= g_hi.y(); ++y) {
      for (int z = g_lo.z(); z <= g_hi.z(); ++z) {
        const Vec3i g(x, y, z);
        const Vec3d c = layer->voxelCenter(g);
        const Vec3d d = c - base_W;
        if (d.x() * d.x() + d.y() * d.y() > r2 || d.z() < config.z_min_m ||
            d.z() > config.z_max_m) {
          continue;
        }
        const TsdfVoxel* seen = layer->voxel(g);
        if (seen && seen->weight >= min_weight) continue;  // observed: left as seen
        Block& block = layer->allocateBlock(layer->blockOfVoxel(g));
        TsdfVoxel* v = layer->voxel(g);
        v->distance = free_distance_m;
        v->weight = min_weight;
        block.setChanged(true);
        ++cleared;
      }
    }
  }
  return cleared;
}

}  // namespace me
