// Voxels seen from a pose inside a sensor frustum, by state: what the TSDF's frustum query returns
// and the volumetric gain (paper eq. 5) consumes. A value type.
#pragma once

#include <cstddef>

namespace me {

struct FrustumCounts {
  std::size_t unknown = 0;
  std::size_t free = 0;
  std::size_t occupied = 0;
  std::size_t total() const { return unknown + free + occupied; }
  bool operator==(const FrustumCounts& o) const {
    return unknown == o.unknown && free == o.free && occupied == o.occupied;
  }
  bool operator!=(const FrustumCounts& o) const { return !(*this == o); }
};

}  // namespace me
