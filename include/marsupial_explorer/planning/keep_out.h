// Keep-out places of the planner: where the robot was commanded along a path and did not move
// (StallMonitor), the map missed something the robot cannot pass — a rock too low for the body
// capsule to see, a ledge under the footprint. Graph nodes inside a keep-out are not sampled and
// edges through one are not kept, so the next paths go around it. Horizontal discs with a
// vertical extent (the robot's level), in the map frame.
#pragma once

#include "marsupial_explorer/common/segment_geometry.h"
#include "marsupial_explorer/common/types.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace me {

struct KeepOut {
  Vec3d center_W = Vec3d::Zero();  //!< at the robot's body height [m]
  double radius_m = 0.3;           //!< horizontal [m]
  double half_height_m = 1.0;      //!< vertical extent either side of the centre [m]

  bool contains(const Vec3d& p) const {
    return std::abs(p.z() - center_W.z()) <= half_height_m &&
           (p - center_W).head<2>().norm() <= radius_m;
  }
  /// Whether the segment a-b passes through the disc (horizontal distance, where the segment is
  /// within the vertical extent at its closest point).
  bool intersects(const Vec3d& a, const Vec3d& b) const {
    const Vec2d c = center_W.head<2>(), a2 = a.head<2>(), b2 = b.head<2>();
    return contains(a + segmentParameter(c, a2, b2) * (b - a));
  }
};

/// True when any of `zones` contains p / is crossed by a-b.
inline bool insideAny(const std::vector<KeepOut>& zones, const Vec3d& p) {
  return std::any_of(zones.begin(), zones.end(), [&](const KeepOut& k) { return k.contains(p); });
}
inline bool crossesAny(const std::vector<KeepOut>& zones, const Vec3d& a, const Vec3d& b) {
  return std::any_of(zones.begin(), zones.end(),
                     [&](const KeepOut& k) { return k.intersects(a, b); });
}

}  // namespace me
