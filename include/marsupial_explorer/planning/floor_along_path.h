// The observed-floor rule of the ground robot (docs/graph_planner_node.md, "The observed-floor
// rule"): the robot is sent only over floor the terrain map M^G has observed under its footprint,
// continuous with the floor it stands on. Where the floor under a ground path ends — a drop or a
// rise of more than the step limit (a ledge, a pit, a platform's side), or floor the map has not
// observed — the path may be driven only to a clearance before that point; an observed end is a
// barrier exactly like stairs going up. The footprint average T^g cannot tell: a node half over
// the unseen floor below a rim reads as drivable from its rim half. Thread-safe (pure).
#pragma once

#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/planning/dtw.h"
#include "marsupial_explorer/planning/map_interfaces.h"

#include <limits>

namespace me {

struct FloorRuleConfig {
  double step_m = 0.05;  //!< spacing of the floor samples along the path [m], > 0
  //! longest unknown stretch read as a gap between LiDAR rings (or a dropout) when floor at the
  //! same height follows [m], >= 0. Short: within the elevation map's 5 m the rings are closer
  //! than its 0.2 m gap fill reaches, so a longer unseen stretch is a crack or a pit
  double max_gap_m = 0.5;
  //! the floor's step limit [m], > 0: the step the robot climbs (the simulated Husky's 0.10 m);
  //! a fall or a rise of the floor larger than this between neighbouring samples ends it (a
  //! ledge, a pit's wall, a step, a platform's side, the first riser of stairs)
  double max_step_m = 0.10;
  //! half the distance between the wheel tracks [m], >= 0: the floor is also sampled along the
  //! two lines this far left and right of the path (unobserved floor there, or floor a step
  //! below or above the centre line's, ends it too; 0 = the centre line only)
  double track_offset_m = 0.3;
  //! the footprint reaches this far ahead of the path's last node [m], >= 0: its floor is
  //! sampled too (half the Husky's length)
  double reach_ahead_m = 0.5;
  //! a node is driven to only when the floor goes on at least this much path beyond it [m],
  //! >= 0: the footprint's half length (0.5 m), the gap fill that extends a rim's floor over
  //! the unseen cells beyond it (0.2 m) and a margin
  double clearance_m = 0.8;
  void validate() const;  //!< throws ConfigError
};

/// Where the floor under a path ends and why.
struct FloorEnd {
  enum class Kind {
    kNone,        //!< the floor goes on to the path's end (and under its last footprint)
    kUnobserved,  //!< unknown floor: a stretch longer than max_gap_m, or to the end
    kDrop,        //!< the floor falls by more than the step limit (seen, or across a gap)
    kRise,        //!< the floor rises by more than the step limit on the centre line
  };
  double at_m = std::numeric_limits<double>::infinity();  //!< path length from the root [m]
  Kind kind = Kind::kNone;
  /// The end is a barrier the map has observed (a drop or a rise), not merely unseen floor.
  bool observed() const { return kind == Kind::kDrop || kind == Kind::kRise; }
};
const char* floorEndKindName(FloorEnd::Kind k);

/// Where the floor under `path` (root first) ends. The floor is terrain.groundHeight (with the
/// map's gap fill) sampled every step_m along the polyline, continued reach_ahead_m past its last
/// node along its last heading. On the centre line, unknown samples before the first known one
/// are skipped (the robot stands there, and its LiDAR does not see the floor around it); after
/// it, the floor ends at the start of an unknown stretch that is longer than max_gap_m, that runs
/// to the end, or that is followed by floor more than max_step_m lower or higher, and where the
/// floor falls or rises by more than max_step_m between samples. On each wheel track
/// (track_offset_m either side) it ends at an unknown stretch as on the centre line, and where the
/// track's floor lies more than max_step_m below or above the centre line's at the same station (a
/// ledge or a low step beside the path; nodes keep the body capsule's 0.45 m from walls, so a
/// track 0.3 m out stays on the floor by a wall). The earliest end counts.
/// Non-finite points end the floor there. Throws ConfigError for a bad config.
FloorEnd floorEndAlong(const Path3d& path, const TerrainMap& terrain,
                       const FloorRuleConfig& config);

/// The path length up to which the robot may be sent along a path whose floor ends at `end`:
/// end.at_m - clearance_m (+infinity when the floor does not end).
inline double drivableLength(const FloorEnd& end, const FloorRuleConfig& config) {
  return end.at_m - config.clearance_m;
}

/// The number of leading nodes of `path` within `drivable_m` of path length from the root (at
/// least 1, the root: the robot stands there).
std::size_t drivableNodes(const Path3d& path, double drivable_m);

}  // namespace me
