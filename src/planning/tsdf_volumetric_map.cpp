#include "marsupial_explorer/planning/tsdf_volumetric_map.h"

#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/polygon_raster.h"

#include <algorithm>
#include <cmath>

namespace me {

void TsdfVolumetricMap::Config::validate() const {
  queries.validate();
  frustum.validate();
  check(band_below_m, GT, band_above_m, "band_below_m");
  check(revision_cell_m, GT, 0.0, "revision_cell_m");
  check(surface_search_m, GT, 0.0, "surface_search_m");
}

TsdfVolumetricMap::TsdfVolumetricMap(const Layer& layer, const Config& config)
    : layer_(layer),
      config_((config.validate(), config)),
      queries_(std::in_place, layer, config.queries),
      directions_S_(MapQueries::frustumDirections(config.frustum)) {}

FrustumCounts TsdfVolumetricMap::frustumCounts(const Transform& T_W_S) const {
  return queries_->frustum(T_W_S, config_.frustum, directions_S_);
}

FootprintStats TsdfVolumetricMap::semanticFootprint(const PlanarPose& pose, double length_m,
                                                    double width_m) const {
  if (!pose.position.allFinite() || !std::isfinite(pose.yaw)) return FootprintStats{};
  const auto corners =
      footprintRectangle(pose.position.x(), pose.position.y(), pose.yaw, length_m, width_m);
  const Polygon2d polygon(corners.begin(), corners.end());
  const double z = pose.position.z();
  return queries_->footprint(polygon, z - config_.band_below_m, z - config_.band_above_m);
}

bool TsdfVolumetricMap::isFree(const Vec3d& p, double radius_m) const {
  return p.allFinite() && !queries_->edgeInCollision(p, p, radius_m);
}

bool TsdfVolumetricMap::isSegmentFree(const Vec3d& a, const Vec3d& b, double radius_m) const {
  return a.allFinite() && b.allFinite() && !queries_->edgeInCollision(a, b, radius_m);
}

std::optional<double> TsdfVolumetricMap::surfaceHeight(double x, double y, double z_hint) const {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z_hint)) return std::nullopt;
  const double vs = layer_.voxelSize();
  const Vec3i top = layer_.voxelIndex(Vec3d(x, y, z_hint));
  const int steps = static_cast<int>(std::ceil(config_.surface_search_m / vs));
  bool free_above = false;
  for (int k = 0; k <= steps; ++k) {
    const Vec3i g(top.x(), top.y(), top.z() - k);
    const VoxelState state = queries_->state(layer_.voxel(g));
    if (state == VoxelState::kOccupied && free_above) return (g.z() + 1) * vs;
    free_above = state == VoxelState::kFree;
  }
  return std::nullopt;
}

Vec3i TsdfVolumetricMap::regionOf(const Vec3d& p) const {
  return (p.array() / config_.revision_cell_m).floor().cast<int>();
}

std::uint64_t TsdfVolumetricMap::revision(const Vec3d& center, double radius_m) const {
  const Vec3i lo = regionOf(center.array() - radius_m);
  const Vec3i hi = regionOf(center.array() + radius_m);
  std::uint64_t latest = epoch_;
  if (region_revisions_.empty()) return latest;
  for (int x = lo.x(); x <= hi.x(); ++x) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int z = lo.z(); z <= hi.z(); ++z) {
        const auto it = region_revisions_.find(Vec3i(x, y, z));
        if (it != region_revisions_.end()) latest = std::max(latest, it->second);
      }
    }
  }
  return latest;
}

void TsdfVolumetricMap::markChanged(const std::vector<Vec3i>& block_indices) {
  const double block_m = layer_.blockSize();
  ++tick_;
  for (const Vec3i& b : block_indices) {
    // A block may straddle regions: count it in each its box touches.
    const Vec3d lo = b.cast<double>() * block_m;
    const Vec3i r0 = regionOf(lo), r1 = regionOf(lo.array() + block_m * (1.0 - 1e-9));
    for (int x = r0.x(); x <= r1.x(); ++x) {
      for (int y = r0.y(); y <= r1.y(); ++y) {
        for (int z = r0.z(); z <= r1.z(); ++z) region_revisions_[Vec3i(x, y, z)] = tick_;
      }
    }
  }
}

void TsdfVolumetricMap::markAllChanged() {
  epoch_ = ++tick_;
  region_revisions_.clear();
  queries_.emplace(layer_, config_.queries);
}

}  // namespace me
