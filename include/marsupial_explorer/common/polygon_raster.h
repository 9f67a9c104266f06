// Scanline rasterization of convex polygons (e.g. the robot footprint, paper §III-A) onto a grid:
// visits the cells whose centres lie inside, one row span at a time. Pure functions, thread-safe.
#pragma once

#include "marsupial_explorer/common/types.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace me {

using Polygon2d = std::vector<Vec2d>;

/// An axis-aligned grid: cell (ix, iy) covers [o + i·res, o + (i+1)·res) along each axis.
struct GridGeometry {
  Vec2d origin_m = Vec2d::Zero();  //!< corner of cell (0, 0) [m]
  double resolution_m = 0.1;       //!< cell edge [m], > 0
  int size_x = 0;                  //!< cells along x
  int size_y = 0;                  //!< cells along y

  Vec2d cellCenter(int ix, int iy) const {
    return origin_m + Vec2d((ix + 0.5) * resolution_m, (iy + 0.5) * resolution_m);
  }
  bool contains(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < size_x && iy < size_y; }
};

/// Cells [ix_begin, ix_end) of row iy.
struct RowSpan {
  int iy = 0;
  int ix_begin = 0;
  int ix_end = 0;
  bool operator==(const RowSpan& o) const {
    return iy == o.iy && ix_begin == o.ix_begin && ix_end == o.ix_end;
  }
};

/// The footprint rectangle of the paper: p = (x, y) + R(yaw)·(s1·l/2, s2·w/2), s1, s2 ∈ {-1, 1},
/// returned counter-clockwise.
std::array<Vec2d, 4> footprintRectangle(double x, double y, double yaw, double length_m,
                                        double width_m);

/// True for a convex polygon of >= 3 finite vertices in either winding (collinear runs allowed).
bool isConvexPolygon(const Vec2d* vertices, std::size_t n);

/// Closed point-in-convex-polygon test (either winding); the brute-force reference.
bool pointInConvexPolygon(const Vec2d& p, const Vec2d* vertices, std::size_t n);

/// Calls visit(iy, ix_begin, ix_end) for every grid row that has cells whose centres lie inside
/// the closed convex polygon, clipped to the grid. Cost: O(rows · n), independent of the grid size.
/// Throws std::invalid_argument for a non-finite or non-convex polygon.
template <typename Visit>
void forEachRowSpanInConvexPolygon(const GridGeometry& grid, const Vec2d* v, std::size_t n,
                                   Visit&& visit) {
  if (!isConvexPolygon(v, n)) {
    throw std::invalid_argument("rasterize: polygon must be convex with >= 3 finite vertices");
  }
  if (!(grid.resolution_m > 0.0) || grid.size_x <= 0 || grid.size_y <= 0) return;
  double y_min = v[0].y(), y_max = v[0].y();
  for (std::size_t i = 1; i < n; ++i) {
    y_min = std::min(y_min, v[i].y());
    y_max = std::max(y_max, v[i].y());
  }
  const double inv_res = 1.0 / grid.resolution_m;
  const int iy_first =
      std::max(0, static_cast<int>(std::ceil((y_min - grid.origin_m.y()) * inv_res - 0.5)));
  const int iy_last = std::min(
      grid.size_y - 1, static_cast<int>(std::floor((y_max - grid.origin_m.y()) * inv_res - 0.5)));
  for (int iy = iy_first; iy <= iy_last; ++iy) {
    const double yc = grid.origin_m.y() + (iy + 0.5) * grid.resolution_m;
    double x_lo = std::numeric_limits<double>::infinity();
    double x_hi = -x_lo;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2d& a = v[i];
      const Vec2d& b = v[(i + 1) % n];
      if ((a.y() - yc) * (b.y() - yc) > 0.0) continue;  // edge entirely above or below
      if (a.y() == b.y()) {                             // horizontal edge on the scanline
        x_lo = std::min({x_lo, a.x(), b.x()});
        x_hi = std::max({x_hi, a.x(), b.x()});
        continue;
      }
      const double x = a.x() + (yc - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      x_lo = std::min(x_lo, x);
      x_hi = std::max(x_hi, x);
    }
    if (!(x_lo <= x_hi)) continue;
    const int ix_begin =
        std::max(0, static_cast<int>(std::ceil((x_lo - grid.origin_m.x()) * inv_res - 0.5)));
    const int ix_end = std::min(
        grid.size_x, static_cast<int>(std::floor((x_hi - grid.origin_m.x()) * inv_res - 0.5)) + 1);
    if (ix_begin < ix_end) visit(iy, ix_begin, ix_end);
  }
}

/// The row spans of a convex polygon (see forEachRowSpanInConvexPolygon), bottom row first.
std::vector<RowSpan> rasterizeConvexPolygon(const GridGeometry& grid, const Polygon2d& polygon);

/// Number of cells whose centres lie inside the polygon.
std::size_t countCells(const std::vector<RowSpan>& spans);

}  // namespace me
