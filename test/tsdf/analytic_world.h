// Analytic test worlds for the TSDF: exact ray casting and signed distance, and a simulated
// organised spinning lidar (rows = elevation, columns = azimuth from -pi). Header-only, used by the
// gtests, the rostest and bench_tsdf. Thread-safe (const).
#pragma once

#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/tsdf/range_image.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace me {
namespace test {

constexpr double kInf = std::numeric_limits<double>::infinity();

class AnalyticWorld {
 public:
  virtual ~AnalyticWorld() = default;
  /// Distance along the unit direction d to the first surface, kInf when none within t_max.
  virtual double raycast(const Vec3d& o, const Vec3d& d, double t_max) const = 0;
  /// Signed distance, > 0 in free space.
  virtual double signedDistance(const Vec3d& p) const = 0;
};

/// Smallest t > eps with o + t·d on the infinite vertical cylinder |(x, y) - c| = r.
inline double hitVerticalCylinder(const Vec3d& o, const Vec3d& d, const Vec2d& c, double r,
                                  bool from_inside) {
  const double ox = o.x() - c.x(), oy = o.y() - c.y();
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a < 1e-12) return kInf;
  const double b = 2 * (ox * d.x() + oy * d.y());
  const double cc = ox * ox + oy * oy - r * r;
  const double disc = b * b - 4 * a * cc;
  if (disc < 0) return kInf;
  const double s = std::sqrt(disc);
  const double t = from_inside ? (-b + s) / (2 * a) : (-b - s) / (2 * a);
  return t > 1e-9 ? t : kInf;
}

/// A ground plane z = ground_z with a solid vertical cylinder (centre, radius, height above the
/// ground) standing on it. The default ground is off the voxel boundaries of 0.05–0.2 m grids.
class CylinderOnPlane : public AnalyticWorld {
 public:
  double ground_z = 0.02;
  Vec2d center = Vec2d(0, 0);
  double radius = 1.0;
  double height = 2.0;

  double raycast(const Vec3d& o_W, const Vec3d& d, double t_max) const override {
    const Vec3d o = o_W - Vec3d(0, 0, ground_z);
    double t = kInf;
    if (d.z() < 0 && o.z() > 0) t = -o.z() / d.z();
    const double tc = hitVerticalCylinder(o, d, center, radius, false);
    if (tc < t && o.z() + tc * d.z() <= height && o.z() + tc * d.z() >= 0) t = tc;
    if (d.z() < 0 && o.z() > height) {  // top cap
      const double tt = (height - o.z()) / d.z();
      const Vec3d p = o + tt * d;
      if (tt < t && (p.head<2>() - center).norm() <= radius) t = tt;
    }
    return t <= t_max ? t : kInf;
  }
  double signedDistance(const Vec3d& p_W) const override {
    const Vec3d p = p_W - Vec3d(0, 0, ground_z);
    const double plane = p.z();
    // exact SDF of a capped cylinder standing on z = 0
    const double dr = (p.head<2>() - center).norm() - radius;
    const double dz = std::max(p.z() - height, -p.z());
    const double outside = std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
    const double cyl = outside + std::min(std::max(dr, dz), 0.0);
    return std::min(plane, cyl);
  }
};

/// A horizontal tunnel along x: free space inside the circle |(y, z)| < radius above a flat floor
/// z = floor_z, closed by end walls at x = ±half_length, with a vertical pillar.
class Tunnel : public AnalyticWorld {
 public:
  double radius = 2.5;
  double floor_z = -1.0;
  double half_length = 18.0;
  Vec2d pillar = Vec2d(6.0, 1.0);
  double pillar_radius = 0.4;

  double raycast(const Vec3d& o, const Vec3d& d, double t_max) const override {
    double t = kInf;
    // tunnel wall (from inside), in the yz plane
    const double a = d.y() * d.y() + d.z() * d.z();
    if (a > 1e-12) {
      const double b = 2 * (o.y() * d.y() + o.z() * d.z());
      const double c = o.y() * o.y() + o.z() * o.z() - radius * radius;
      const double disc = b * b - 4 * a * c;
      if (disc >= 0) t = std::min(t, (-b + std::sqrt(disc)) / (2 * a));
    }
    if (d.z() < 0) t = std::min(t, (floor_z - o.z()) / d.z());
    if (d.x() > 0) t = std::min(t, (half_length - o.x()) / d.x());
    if (d.x() < 0) t = std::min(t, (-half_length - o.x()) / d.x());
    const double tp = hitVerticalCylinder(o, d, pillar, pillar_radius, false);
    t = std::min(t, tp);
    return t <= t_max ? t : kInf;
  }
  double signedDistance(const Vec3d& p) const override {
    const double wall = radius - std::hypot(p.y(), p.z());
    const double floor = p.z() - floor_z;
    const double ends = half_length - std::fabs(p.x());
    const double pil = (p.head<2>() - pillar).norm() - pillar_radius;
    return std::min({wall, floor, ends, pil});
  }
};

struct LidarModel {
  int rows = 64;
  int cols = 1024;
  double min_elevation_rad = -0.39;  //!< ±22.5°, like a 64-beam Ouster
  double max_elevation_rad = 0.39;
  double max_range_m = 100.0;  //!< no return beyond (NaN point)

  RangeImageGeometry geometry() const {
    RangeImageGeometry g;
    g.width = cols;
    g.height = rows;
    g.min_elevation_rad = static_cast<float>(min_elevation_rad);
    g.max_elevation_rad = static_cast<float>(max_elevation_rad);
    return g;
  }
  Vec3d direction(int row, int col) const {
    const double el =
        min_elevation_rad + row * (max_elevation_rad - min_elevation_rad) / std::max(1, rows - 1);
    const double az = -M_PI + (col + 0.5) * 2 * M_PI / cols;
    return Vec3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  }
};

/// An organised scan (row-major, rows × cols) in the sensor frame; NaN where nothing is hit.
inline std::vector<Vec3f> simulateScan(const AnalyticWorld& world, const Transform& T_W_S,
                                       const LidarModel& lidar) {
  std::vector<Vec3f> points(static_cast<std::size_t>(lidar.rows) * lidar.cols);
  const Vec3d o = T_W_S.translation();
  for (int r = 0; r < lidar.rows; ++r) {
    for (int c = 0; c < lidar.cols; ++c) {
      const Vec3d d_S = lidar.direction(r, c);
      const double t = world.raycast(o, T_W_S.linear() * d_S, lidar.max_range_m);
      points[static_cast<std::size_t>(r) * lidar.cols + c] =
          t < kInf ? Vec3f((d_S * t).cast<float>()) : Vec3f::Constant(kUnknownF);
    }
  }
  return points;
}

}  // namespace test
}  // namespace me
