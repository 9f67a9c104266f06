// Where the floor under a ground path ends, read from the terrain map M^G: the deployment zone
// keeps a clearance before it (DeploymentDetectorConfig::zone_floor_clearance_m), so the robot is
// not sent to park with its front over a pit's rim. The footprint average T^g cannot tell: a node
// half over the unseen floor below a rim reads as drivable from its rim half. Thread-safe (pure).
#pragma once

#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/planning/dtw.h"
#include "marsupial_explorer/planning/map_interfaces.h"

namespace me {

struct FloorEndConfig {
  double step_m = 0.05;      //!< spacing of the floor samples along the path [m], > 0
  double max_gap_m = 1.5;    //!< longest unknown stretch bridged by known floor at its height [m]
  double max_drop_m = 0.25;  //!< a fall of the floor larger than this between samples ends it [m]
  void validate() const;     //!< throws ConfigError
};

/// The path length from the path's first point (root) at which its floor ends, or +infinity.
/// The floor is terrain.groundHeight (with the map's gap fill) sampled every step_m along the
/// polyline. Unknown samples before the first known one are skipped (the robot stands there, and
/// its LiDAR does not see the floor around it). After it, the floor ends at the start of an
/// unknown stretch that is longer than max_gap_m, that runs to the path's end, or that is
/// followed by floor more than max_drop_m lower (an unseen pit; shorter stretches between floor
/// at one height are the gaps between LiDAR rings), and where the floor falls by more than
/// max_drop_m. Non-finite points end the floor there. Throws ConfigError for a bad config.
double floorEndAlong(const Path3d& path, const TerrainMap& terrain, const FloorEndConfig& config);

}  // namespace me
