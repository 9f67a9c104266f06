// Building a whole ElevationMap (with its risk layers) from one cloud in the map frame: the core
// of the offline terrain_risk tool, shared with the tests. Free function, thread-safe.
#pragma once

#include "marsupial_explorer/elevation/elevation_params.h"

#include <memory>
#include <optional>
#include <vector>

namespace me {

/// The map's square or rectangular extent: the cloud's xy bounds (automatic) or a square.
struct CloudExtent {
  bool automatic = true;
  double center_x_m = 0.0;  //!< when !automatic [m]
  double center_y_m = 0.0;  //!< [m]
  double size_m = 10.0;     //!< side of the square [m], > 0
};

struct CloudMap {
  std::unique_ptr<ElevationMap> map;
  IntegrationStats stats;
};

/// Sizes the map to the extent (params.map.length_*_m are replaced), fuses every point with the
/// zero-range noise, then computes every risk layer. The height band applies only when
/// band_ground_z_m is given. Throws ConfigError for bad parameters or an empty automatic extent.
CloudMap buildMapFromCloud(const std::vector<Vec3f>& points_M, ElevationParams params,
                           const CloudExtent& extent, std::optional<double> band_ground_z_m);

}  // namespace me
