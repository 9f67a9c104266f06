// Test and benchmark worlds for the planner on the real map adapters: tunnels as a union of
// axis-aligned corridors (floor z = 0, ceiling `ceiling_m`) written straight into a TSDF layer
// (observed within `known_radius_m` of the origin, walls at least 0.6 m thick so frustum
// samples cannot step through them) and the matching TraversabilityGrid (T^g = 1 on corridor
// floors, 0 at walls and on barrier patches).
#pragma once

#include "marsupial_explorer/common/traversability_grid.h"
#include "marsupial_explorer/tsdf/layer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace me::test {

struct Rect {
  double x0, x1, y0, y1;
  bool contains(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
  /// Distance from an inside point to the rectangle's edges (negative outside).
  double inside(double x, double y) const { return std::min({x - x0, x1 - x, y - y0, y1 - y}); }
};

/// A vertical shaft up from the corridors' floor: air within radius_m of (x, y) up to top_m,
/// observed only up to observed_top_m (unknown above, as the ground robot's LiDAR leaves it).
struct Shaft {
  double x, y, radius_m, top_m, observed_top_m;
};

struct CorridorTsdfWorld {
  std::vector<Rect> corridors;
  std::vector<Rect> barriers;  //!< T^g = 0 patches (e.g. stairs) on the floor
  std::vector<Shaft> shafts;
  double ceiling_m = 2.5;
  double known_radius_m = 7.0;
  double voxel_m = 0.2;
  //! nothing above this height is observed (a ceiling the LiDAR has not seen yet)
  double observed_top_m = std::numeric_limits<double>::infinity();
  float floor_traversability = 0.9f;  //!< T^s of floor voxels

  /// Signed distance to the free space's boundary in xy (positive inside a corridor).
  double wallDistance(double x, double y) const {
    double best = -std::numeric_limits<double>::infinity();
    for (const auto& c : corridors) best = std::max(best, c.inside(x, y));
    return best;
  }
  /// Signed distance to the boundary of the air at c (positive inside), corridors and shafts.
  double airDistance(const Vec3d& c) const {
    double d = std::min({c.z(), ceiling_m - c.z(), wallDistance(c.x(), c.y())});
    for (const auto& s : shafts) {
      const double r = std::hypot(c.x() - s.x, c.y() - s.y);
      d = std::max(d, std::min({s.radius_m - r, s.top_m - c.z(), c.z()}));
    }
    return d;
  }
  /// Whether the voxel at c was observed.
  bool observed(const Vec3d& c) const {
    if (c.z() > observed_top_m) return false;
    for (const auto& s : shafts) {
      if (c.z() > s.observed_top_m && std::hypot(c.x() - s.x, c.y() - s.y) < s.radius_m + 0.6) {
        return false;
      }
    }
    return true;
  }

  Layer layer() const {
    Layer layer(Layer::Config{voxel_m, 8});
    const double margin = std::max(3.0 * voxel_m, 0.6);  // thicker than a frustum sample step
    const int n = static_cast<int>(std::ceil((known_radius_m + margin) / voxel_m));
    double top = ceiling_m;
    for (const auto& sh : shafts) top = std::max(top, sh.top_m);
    const int nz = static_cast<int>(std::ceil((top + margin) / voxel_m));
    const int z0 = -static_cast<int>(std::ceil(margin / voxel_m));
    for (int gx = -n; gx < n; ++gx) {
      for (int gy = -n; gy < n; ++gy) {
        const Vec3d c0 = layer.voxelCenter(Vec3i(gx, gy, 0));
        if (std::hypot(c0.x(), c0.y()) > known_radius_m) continue;
        const double wall = wallDistance(c0.x(), c0.y());
        for (int gz = z0; gz < nz; ++gz) {
          const Vec3i g(gx, gy, gz);
          const Vec3d c = layer.voxelCenter(g);
          const double air = airDistance(c);
          if (air < -margin || !observed(c)) continue;  // deep inside rock, or not seen
          const double d = air - 0.5 * voxel_m;
          layer.allocateBlock(layer.blockOfVoxel(g));
          TsdfVoxel* v = layer.voxel(g);
          v->distance = static_cast<float>(d);
          v->weight = 10.0f;
          if (d < 0.5 * voxel_m && c.z() < voxel_m && wall > 0.0) {
            v->traversability = floor_traversability;
            v->traversability_weight = 10.0f;
          }
        }
      }
    }
    return layer;
  }

  /// The elevation grid over [-extent, extent]² at `resolution_m` (floor height z = voxel_m).
  TraversabilityGrid grid(double extent_m, double resolution_m) const {
    TraversabilityGrid g;
    g.header.frame_id = "map";
    g.geometry.origin_m = Vec2d(-extent_m, -extent_m);
    g.geometry.resolution_m = resolution_m;
    g.geometry.size_x = g.geometry.size_y =
        static_cast<int>(std::lround(2 * extent_m / resolution_m));
    g.allocate();
    for (int iy = 0; iy < g.geometry.size_y; ++iy) {
      for (int ix = 0; ix < g.geometry.size_x; ++ix) {
        const Vec2d c = g.geometry.cellCenter(ix, iy);
        if (c.norm() > known_radius_m) continue;
        const std::size_t i = g.index(ix, iy);
        g.elevation[i] = static_cast<float>(voxel_m);
        bool free = wallDistance(c.x(), c.y()) > 0.0;
        for (const auto& b : barriers) free = free && !b.contains(c.x(), c.y());
        g.traversability[i] = free ? 1.0f : 0.0f;
        g.risk[i] = 1.0f - g.traversability[i];
      }
    }
    return g;
  }
};

}  // namespace me::test
