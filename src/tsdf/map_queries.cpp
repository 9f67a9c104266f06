#include "marsupial_explorer/tsdf/map_queries.h"

#include "marsupial_explorer/common/config_check.h"

#include "cached_reader.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace me {

void FrustumConfig::validate() const {
  checkInRange(horizontal_fov_rad, 1e-3, 2 * M_PI, "horizontal_fov_rad");
  checkInRange(vertical_fov_rad, 1e-3, M_PI - 1e-3, "vertical_fov_rad");
  check(max_range_m, GT, 0.0, "max_range_m");
  check(subsample_m, GT, 0.0, "subsample_m");
}

void MapQueries::Config::validate() const { state.validate(); }

MapQueries::MapQueries(const Layer& layer, const Config& config) : layer_(layer), config_(config) {
  config_.validate();
  occupied_distance_m_ =
      config_.state.occupied_distance_voxels * static_cast<float>(layer_.voxelSize());
}

VoxelState MapQueries::state(const Vec3d& p_W) const { return state(layer_.voxelAt(p_W)); }

float MapQueries::distance(const Vec3d& p_W) const {
  const TsdfVoxel* v = layer_.voxelAt(p_W);
  return v && v->weight >= config_.state.min_weight ? v->distance : kUnknownF;
}

FootprintStats MapQueries::footprint(const Polygon2d& polygon_W, double z_min_m,
                                     double z_max_m) const {
  if (!isConvexPolygon(polygon_W.data(), polygon_W.size())) {
    throw std::invalid_argument("footprint: polygon must be convex with >= 3 finite vertices");
  }
  if (!(z_min_m <= z_max_m)) throw std::invalid_argument("footprint: z_min_m must be <= z_max_m");
  const double vs = layer_.voxelSize();
  Vec2d lo = polygon_W[0], hi = polygon_W[0];
  for (const Vec2d& p : polygon_W) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // A grid aligned with the voxel columns covering the polygon.
  const Vec2i i_lo = (lo / vs).array().floor().cast<int>();
  const Vec2i i_hi = (hi / vs).array().floor().cast<int>();
  GridGeometry grid;
  grid.origin_m = i_lo.cast<double>() * vs;
  grid.resolution_m = vs;
  grid.size_x = i_hi.x() - i_lo.x() + 1;
  grid.size_y = i_hi.y() - i_lo.y() + 1;
  // Voxel centres (k + 0.5)·vs within [z_min, z_max].
  const int kz0 = static_cast<int>(std::ceil(z_min_m / vs - 0.5));
  const int kz1 = static_cast<int>(std::floor(z_max_m / vs - 0.5));
  CachedReader reader(layer_);
  double sum = 0.0;
  std::size_t n = 0, columns = 0, empty_columns = 0;
  float t_min = std::numeric_limits<float>::infinity();
  forEachRowSpanInConvexPolygon(
      grid, polygon_W.data(), polygon_W.size(), [&](int iy, int ix0, int ix1) {
        for (int ix = ix0; ix < ix1; ++ix) {
          ++columns;
          bool any = false;
          for (int kz = kz0; kz <= kz1; ++kz) {
            const TsdfVoxel* v = reader.voxel(Vec3i(i_lo.x() + ix, i_lo.y() + iy, kz));
            if (state(v) != VoxelState::kOccupied || !(v->traversability_weight > 0.f)) continue;
            any = true;
            sum += v->traversability;
            t_min = std::min(t_min, v->traversability);
            ++n;
          }
          empty_columns += !any;
        }
      });
  FootprintStats s;
  s.cell_count = static_cast<std::uint32_t>(columns);
  s.unknown_fraction = columns ? static_cast<float>(empty_columns) / columns : 1.f;
  if (n > 0) {
    s.trav_avg = static_cast<float>(sum / n);
    s.trav_min = t_min;
  }
  return s;
}

bool MapQueries::edgeInCollision(const Vec3d& a, const Vec3d& b, double radius_m) const {
  const Vec3d lo = a.cwiseMin(b).array() - radius_m;
  const Vec3d hi = a.cwiseMax(b).array() + radius_m;
  const Vec3i g_lo = layer_.voxelIndex(lo), g_hi = layer_.voxelIndex(hi);
  const Vec3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double r2 = radius_m * radius_m;
  CachedReader reader(layer_);
  for (int z = g_lo.z(); z <= g_hi.z(); ++z) {
    for (int y = g_lo.y(); y <= g_hi.y(); ++y) {
      for (int x = g_lo.x(); x <= g_hi.x(); ++x) {
        const Vec3i g(x, y, z);
        const Vec3d c = layer_.voxelCenter(g);
        const double t = len2 > 0 ? std::clamp((c - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        if ((a + t * ab - c).squaredNorm() > r2) continue;
        const VoxelState s = state(reader.voxel(g));
        if (s == VoxelState::kOccupied ||
            (s == VoxelState::kUnknown && config_.unknown_is_occupied)) {
          return true;
        }
      }
    }
  }
  return false;
}

}  // namespace me
