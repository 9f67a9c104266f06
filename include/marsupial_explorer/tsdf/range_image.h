// A spherical range image of one scan in the sensor frame: azimuth columns over 360°, elevation
// rows over [min, max]; each pixel keeps the nearest return (points in one pixel are one ray
// bundle), its traversability and the cosine between ray and estimated surface normal. Values,
// thread-safe to read.
#pragma once

#include "marsupial_explorer/common/types.h"

#include <cmath>
#include <cstdint>
#include <vector>

namespace me {

/// atan2 with |error| < 1e-5 rad and no branches (vectorises), ~5x faster than std::atan2; the
/// projective integration's hot loop. atan2(0, 0) = 0.
inline float fastAtan2(float y, float x) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float mx = ax > ay ? ax : ay;
  const float mn = ax > ay ? ay : ax;
  const float a = mn / (mx + 1e-30f);
  const float s = a * a;
  // minimax polynomial for atan on [0, 1]
  float r = a * (0.99986600f +
                 s * (-0.33029950f + s * (0.18014100f + s * (-0.08513300f + s * 0.02083510f))));
  // Quadrant fixes as arithmetic blends: GCC if-converts these and vectorises the caller's loop.
  const float steep = ay > ax ? 1.f : 0.f;
  r += steep * (1.57079637f - 2.f * r);
  const float left = x < 0.f ? 1.f : 0.f;
  r += left * (3.14159274f - 2.f * r);
  return y < 0.f ? -r : r;
}

struct RangeImageGeometry {
  int width = 1024;                 //!< azimuth columns over [-pi, pi)
  int height = 64;                  //!< elevation rows over [min, max]
  float min_elevation_rad = -0.4f;  //!< centre of row 0 [rad]
  float max_elevation_rad = 0.4f;   //!< centre of the last row [rad]
  void validate() const;
  float azimuthStep() const { return 6.2831853f / static_cast<float>(width); }
  float elevationStep() const {
    return height > 1 ? (max_elevation_rad - min_elevation_rad) / static_cast<float>(height - 1)
                      : 0.01f;
  }
  /// Pixel of a direction; false when the elevation falls outside the rows.
  bool project(float azimuth_rad, float elevation_rad, int* row, int* col) const {
    const float fr = (elevation_rad - min_elevation_rad) / elevationStep() + 0.5f;
    if (!(fr >= 0.f) || fr >= static_cast<float>(height)) return false;
    *row = static_cast<int>(fr);
    int c = static_cast<int>((azimuth_rad + 3.14159265f) / azimuthStep());
    *col = c >= width ? c - width : (c < 0 ? c + width : c);
    return true;
  }
};

class RangeImage {
 public:
  struct Config {
    float max_range_m = 20.f;  //!< returns farther are clipped (see allow_clearing) [m]
    float min_range_m = 0.3f;  //!< nearer returns are dropped (robot body) [m]
    bool allow_clearing =
        true;  //!< returns beyond max range clear free space up to clearing_range_m
    float clearing_range_m = 10.f;  //!< [m], <= max_range_m
    float max_normal_jump_m =
        0.3f;  //!< neighbours farther apart in range are not used for normals [m]
    //! An empty pixel next to returns is free up to (nearest neighbour range - fill_margin_m):
    //! gives the voxels between rays the free space a voxel-wise ray caster would carve [m]
    bool fill_empty_pixels = true;
    float fill_margin_m = 0.3f;
    float min_incidence_cos = 0.1f;  //!< lower clamp of |cos(ray, normal)|
    void validate() const;
  };
  static constexpr float kEmpty = -1.f;      //!< no return in the pixel
  static constexpr std::uint8_t kHit = 1;    //!< a return
  static constexpr std::uint8_t kClear = 2;  //!< a ray without return: free up to range

  RangeImage(const RangeImageGeometry& geometry, const Config& config);

  /// Bins points given in the sensor frame (non-finite skipped); traversability may be empty.
  /// Returns the number of points used.
  std::size_t build(const std::vector<Vec3f>& points_S, const std::vector<float>& traversability);
  /// Geometry from the points' elevations with `rows` rows (organised lidar) and `cols` columns.
  static RangeImageGeometry fitGeometry(const std::vector<Vec3f>& points_S, int rows, int cols);

  const RangeImageGeometry& geometry() const { return geometry_; }
  const Config& config() const { return config_; }
  int width() const { return geometry_.width; }
  int height() const { return geometry_.height; }
  std::size_t idx(int row, int col) const {
    return static_cast<std::size_t>(row) * geometry_.width + col;
  }
  float range(std::size_t i) const { return range_[i]; }
  std::uint8_t kind(std::size_t i) const { return kind_[i]; }
  float traversability(std::size_t i) const { return trav_[i]; }
  float incidenceCos(std::size_t i) const { return cos_[i]; }
  /// Unit surface normal towards the sensor; zero when it could not be estimated.
  const Vec3f& normal(std::size_t i) const { return normal_[i]; }
  const Vec3f& point(std::size_t i) const { return point_[i]; }  //!< nearest return (or clear end)
  std::size_t hitCount() const { return hits_; }
  std::size_t clearCount() const { return clears_; }

 private:
  void estimateIncidence();
  void fillEmptyPixels();
  RangeImageGeometry geometry_;
  Config config_;
  std::vector<float> range_;
  std::vector<std::uint8_t> kind_;
  std::vector<float> trav_;
  std::vector<float> cos_;
  std::vector<Vec3f> normal_;
  std::vector<Vec3f> point_;
  std::size_t hits_ = 0, clears_ = 0;
};

}  // namespace me
