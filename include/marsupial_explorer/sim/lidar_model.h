// A spinning multi-beam LiDAR (default Ouster OS1-64) ray-cast in a World: an organised scan
// (rows = rings, top beam first) with range noise, dropouts and material reflectivity.
// Immutable after construction; scan() is thread-safe.
#pragma once

#include "marsupial_explorer/common/terrain_class.h"
#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/sim/world.h"

#include <cstdint>
#include <vector>

namespace me {

/// One return, in the sensor frame. Invalid returns have NaN x, y, z and intensity 0.
struct LidarPoint {
  float x = kUnknownF, y = kUnknownF, z = kUnknownF;  //!< [m]
  float intensity = 0.0f;  //!< calibrated reflectivity · 255 · cos(incidence), [0, 255]
  std::uint32_t t_ns = 0;  //!< time of the column after the scan stamp [ns]
  std::uint16_t ring = 0;  //!< beam index, 0 = top
};

/// An organised scan: points[row * width + col], row = ring.
struct LidarScan {
  int height = 0;  //!< rings
  int width = 0;   //!< columns
  std::vector<LidarPoint> points;
  std::vector<std::uint8_t> terrain_class;  //!< ground truth per point, kNoTerrainClass if invalid
  std::size_t validCount() const;
};

class LidarModel {
 public:
  struct Config {
    int beams = 64;                      //!< rings, >= 1
    int columns = 1024;                  //!< azimuth samples per revolution, >= 1
    double vertical_fov_deg = 45.0;      //!< top to bottom beam [deg], in [0, 180)
    double vertical_center_deg = 0.0;    //!< elevation of the middle of the fan [deg]
    double min_range_m = 0.3;            //!< [m], >= 0
    double max_range_m = 50.0;           //!< [m], > min_range_m
    double range_noise_m = 0.015;        //!< sigma of the range noise [m], >= 0
    double dropout_probability = 0.005;  //!< per return, scaled by the material, in [0, 1]
    double scan_period_s = 0.1;          //!< one revolution [s], > 0 (fills t)
    void validate() const;
  };

  LidarModel() : LidarModel(Config()) {}
  explicit LidarModel(const Config& config);
  const Config& config() const { return config_; }

  /// Unit beam direction of (row, col) in the sensor frame (x forward, z up). Column c looks at
  /// azimuth pi - 2·pi·c / columns (the sweep starts behind the sensor and turns clockwise).
  const Vec3d& direction(int row, int col) const { return dirs_S_[row * config_.columns + col]; }

  /// One revolution from the sensor pose T_W_S, all columns from that pose (motion-compensated).
  /// The same seed gives the same scan.
  LidarScan scan(const World& world, const Transform& T_W_S, std::uint64_t seed) const;
  /// The noise-free range of every beam [m] (NaN: no return), for tests.
  std::vector<double> trueRanges(const World& world, const Transform& T_W_S) const;

 private:
  Config config_;
  std::vector<Vec3d> dirs_S_;
};

}  // namespace me
