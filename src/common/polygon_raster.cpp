#include "marsupial_explorer/common/polygon_raster.h"

namespace me {

std::array<Vec2d, 4> footprintRectangle(double x, double y, double yaw, double length_m,
                                        double width_m) {
  const double lh = 0.5 * length_m;
  const double wh = 0.5 * width_m;
  const Eigen::Rotation2Dd R(yaw);
  const Vec2d c(x, y);
  // (s1, s2) = (+,+) (-,+) (-,-) (+,-): counter-clockwise for positive extents.
  return {c + R * Vec2d(lh, wh), c + R * Vec2d(-lh, wh), c + R * Vec2d(-lh, -wh),
          c + R * Vec2d(lh, -wh)};
}

namespace {
double cross(const Vec2d& o, const Vec2d& a, const Vec2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}
}  // namespace

bool isConvexPolygon(const Vec2d* v, std::size_t n) {
  if (v == nullptr || n < 3) return false;
  for (std::size_t i = 0; i < n; ++i) {
    if (!v[i].allFinite()) return false;
  }
  int sign = 0;
  double area2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double c = cross(v[i], v[(i + 1) % n], v[(i + 2) % n]);
    area2 += v[i].x() * v[(i + 1) % n].y() - v[(i + 1) % n].x() * v[i].y();
    if (c == 0.0) continue;
    const int s = c > 0.0 ? 1 : -1;
    if (sign == 0) {
      sign = s;
    } else if (s != sign) {
      return false;
    }
  }
  if (sign == 0 || area2 == 0.0) return false;  // degenerate: all points collinear
  // A star polygon turns consistently but winds more than once: its turning adds past 2·pi.
  double turning = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2d e0 = v[(i + 1) % n] - v[i];
    const Vec2d e1 = v[(i + 2) % n] - v[(i + 1) % n];
    turning += std::atan2(e0.x() * e1.y() - e0.y() * e1.x(), e0.dot(e1));
  }
  return std::abs(std::abs(turning) - 2.0 * M_PI) < 1e-6;
}

bool pointInConvexPolygon(const Vec2d& p, const Vec2d* v, std::size_t n) {
  int sign = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double c = cross(v[i], v[(i + 1) % n], p);
    if (c == 0.0) continue;
    const int s = c > 0.0 ? 1 : -1;
    if (sign == 0) {
      sign = s;
    } else if (s != sign) {
      return false;
    }
  }
  return true;
}

std::vector<RowSpan> rasterizeConvexPolygon(const GridGeometry& grid, const Polygon2d& polygon) {
  std::vector<RowSpan> spans;
  forEachRowSpanInConvexPolygon(grid, polygon.data(), polygon.size(),
                                [&spans](int iy, int b, int e) {
                                  spans.push_back({iy, b, e});
                                });
  return spans;
}

std::size_t countCells(const std::vector<RowSpan>& spans) {
  std::size_t n = 0;
  for (const auto& s : spans) n += static_cast<std::size_t>(s.ix_end - s.ix_begin);
  return n;
}

}  // namespace me
