// FootprintQuery: geometric traversability under the robot's bounding-box rectangle (paper
// §III-A): the polygon p = (x, y) + R(psi)·(s1·l/2, s2·w/2) → cells whose centres lie inside
// (scanline rasterization) → T^g_avg, T^g_min, unknown fraction, cell count. Works on the
// circular layer of an ElevationMap or on a linear TraversabilityGrid. Const, thread-safe.
#pragma once

#include "marsupial_explorer/common/traversability_grid.h"
#include "marsupial_explorer/elevation/elevation_map.h"

#include <vector>

namespace me {

struct Pose2d {
  double x = 0.0;    //!< [m], map frame
  double y = 0.0;    //!< [m]
  double yaw = 0.0;  //!< [rad]
};

class FootprintQuery {
 public:
  struct Config {
    double length_m = 0.99;  //!< footprint length l along the heading [m], > 0
    double width_m = 0.67;   //!< footprint width w [m], > 0
    void validate() const;
  };

  explicit FootprintQuery(const Config& config);
  const Config& config() const { return config_; }

  /// Statistics of the traversability layer under the configured footprint at a pose. A
  /// non-finite pose gives cell_count 0 and unknown_fraction 1.
  FootprintStats query(const GridLayerView& traversability, const Pose2d& pose) const;
  /// The same with an explicit footprint size (<= 0 means the configured one).
  FootprintStats query(const GridLayerView& traversability, const Pose2d& pose, double length_m,
                       double width_m) const;
  /// One query per pose.
  std::vector<FootprintStats> queryBatch(const GridLayerView& traversability,
                                         const std::vector<Pose2d>& poses) const;

 private:
  Config config_;
};

}  // namespace me
