// Analytic maps for planner tests: free space is a union of axis-aligned corridors (floor at
// z = 0, ceiling at `ceiling_m`), observed within `known_radius_m` of the start; terrain T^g and
// T^s come from rectangular patches. Frustum counts sample the sensor's sphere on a 0.5 m lattice
// and keep the lattice points in line of sight (a test double for the TSDF's counts).
#pragma once

#include "marsupial_explorer/common/polygon_raster.h"
#include "marsupial_explorer/planning/map_interfaces.h"

#include <cmath>
#include <vector>

namespace me::test {

struct Box2 {
  double x0, x1, y0, y1;
  bool contains(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

struct Patch {
  Box2 area;
  float trav_geometric;
  float trav_semantic;
};

class CorridorWorld : public TerrainMap, public VolumetricMap {
 public:
  std::vector<Box2> corridors;
  std::vector<Patch> patches;
  Vec2d known_center = Vec2d::Zero();
  double known_radius_m = 8.0;
  double ceiling_m = 3.0;
  double sensor_range_m = 6.0;
  double lattice_m = 0.5;
  double cell_m = 0.1;  //!< footprint sampling resolution

  bool inCorridor(double x, double y) const {
    for (const auto& c : corridors)
      if (c.contains(x, y)) return true;
    return false;
  }
  bool known(double x, double y) const {
    return (Vec2d(x, y) - known_center).norm() <= known_radius_m;
  }
  // Terrain -----------------------------------------------------------------------------------
  std::optional<double> groundHeight(double x, double y, double) const override {
    if (!inCorridor(x, y) || !known(x, y)) return std::nullopt;
    return 0.0;
  }
  FootprintStats footprint(const PlanarPose& pose, double l, double w, bool semantic) const {
    const auto rect = footprintRectangle(pose.position.x(), pose.position.y(), pose.yaw, l, w);
    GridGeometry grid{Vec2d(-50, -50), cell_m, 1000, 1000};
    FootprintStats s;
    double sum = 0.0;
    std::uint32_t known_cells = 0;
    s.trav_min = 1.0f;
    forEachRowSpanInConvexPolygon(grid, rect.data(), rect.size(), [&](int iy, int b, int e) {
      for (int ix = b; ix < e; ++ix) {
        ++s.cell_count;
        const Vec2d c = grid.cellCenter(ix, iy);
        if (!known(c.x(), c.y())) continue;
        float t = inCorridor(c.x(), c.y()) ? 1.0f : 0.0f;  // walls are untraversable
        if (semantic && t > 0.0f) t = 0.9f;
        for (const auto& p : patches)
          if (p.area.contains(c.x(), c.y())) t = semantic ? p.trav_semantic : p.trav_geometric;
        sum += t;
        s.trav_min = std::min(s.trav_min, t);
        ++known_cells;
      }
    });
    s.trav_avg = known_cells ? static_cast<float>(sum / known_cells) : kUnknownF;
    if (!known_cells) s.trav_min = kUnknownF;
    s.unknown_fraction = s.cell_count ? 1.0f - float(known_cells) / s.cell_count : 1.0f;
    return s;
  }
  FootprintStats geometricFootprint(const PlanarPose& p, double l, double w) const override {
    return footprint(p, l, w, false);
  }
  // Volume ------------------------------------------------------------------------------------
  FootprintStats semanticFootprint(const PlanarPose& p, double l, double w) const override {
    return footprint(p, l, w, true);
  }
  bool isFree(const Vec3d& p, double r) const override {
    if (p.z() - r < 0.0 || p.z() + r > ceiling_m) return false;
    for (double dx : {-r, 0.0, r})
      for (double dy : {-r, 0.0, r})
        if (!inCorridor(p.x() + dx, p.y() + dy)) return false;
    return true;
  }
  bool isSegmentFree(const Vec3d& a, const Vec3d& b, double r) const override {
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.1)));
    for (int i = 0; i <= n; ++i)
      if (!isFree(a + (b - a) * (double(i) / n), r)) return false;
    return true;
  }
  FrustumCounts frustumCounts(const Transform& T_W_S) const override {
    ++frustum_calls;
    FrustumCounts c;
    const Vec3d o = T_W_S.translation();
    const int n = static_cast<int>(sensor_range_m / lattice_m);
    for (int i = -n; i <= n; ++i)
      for (int j = -n; j <= n; ++j)
        for (int k = -n; k <= n; ++k) {
          const Vec3d p = o + lattice_m * Vec3d(i, j, k);
          if ((p - o).norm() > sensor_range_m || p.z() < -0.5 || p.z() > ceiling_m + 0.5) continue;
          if (occluded(o, p)) continue;  // only what a sensor at o could see counts
          if (!known(p.x(), p.y())) {
            ++c.unknown;
          } else if (freeSpace(p)) {
            ++c.free;
          } else {
            ++c.occupied;
          }
        }
    return c;
  }
  std::uint64_t revision(const Vec3d&, double) const override { return revision_value; }
  bool freeSpace(const Vec3d& p) const {
    return inCorridor(p.x(), p.y()) && p.z() > 0.0 && p.z() < ceiling_m;
  }
  // True when the straight line from o to p crosses a known occupied point before reaching p
  // (unknown space does not occlude, as in a TSDF).
  bool occluded(const Vec3d& o, const Vec3d& p) const {
    const double len = (p - o).norm();
    for (double s = 0.25; s < len - 0.25; s += 0.25) {
      const Vec3d q = o + (p - o) * (s / len);
      if (known(q.x(), q.y()) && !freeSpace(q)) return true;
    }
    return false;
  }

  std::uint64_t revision_value = 0;
  mutable std::size_t frustum_calls = 0;
};

}  // namespace me::test
