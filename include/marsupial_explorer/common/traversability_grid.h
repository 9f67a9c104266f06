// Core twin of TraversabilityGrid.msg: a 2.5D map's layers in row-major order (NaN = unknown),
// and the footprint statistics of QueryFootprint.srv. Values, thread-safe.
#pragma once

#include "marsupial_explorer/common/polygon_raster.h"
#include "marsupial_explorer/common/types.h"

#include <cstdint>
#include <string>
#include <vector>

namespace me {

struct TraversabilityGrid {
  Header header;
  GridGeometry geometry;              //!< origin = corner of cell (0, 0) in header.frame_id
  double origin_z_m = 0.0;            //!< z of the origin point (the message's origin.z)
  std::vector<float> elevation;       //!< [m]
  std::vector<float> variance;        //!< [m^2]
  std::vector<float> slope_rad;       //!< [rad]
  std::vector<float> roughness_m;     //!< [m]
  std::vector<float> step_m;          //!< [m]
  std::vector<float> risk;            //!< R, paper eq. 1
  std::vector<float> traversability;  //!< T^g in [0, 1]

  std::size_t cellCount() const {
    return static_cast<std::size_t>(geometry.size_x) * static_cast<std::size_t>(geometry.size_y);
  }
  std::size_t index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(geometry.size_x) +
           static_cast<std::size_t>(ix);
  }
  /// Resizes every layer to the grid's cell count, filled with NaN.
  void allocate();
  /// Empty string when sizes, resolution and layer lengths agree; else what is wrong.
  std::string validate() const;
};

/// Traversability under a footprint (QueryFootprint.srv response).
struct FootprintStats {
  float trav_avg = kUnknownF;  //!< mean over known cells, NaN if none
  float trav_min = kUnknownF;
  float unknown_fraction = 1.0f;
  std::uint32_t cell_count = 0;  //!< cells whose centres lie inside the footprint
};

}  // namespace me
