// What the robot is sent along after a planning cycle (the node publishes it as `planned_path`)
// and the way point it steers to on it (`way_point`). Thread-safe (pure).
#pragma once

#include "marsupial_explorer/planning/dtw.h"
#include "marsupial_explorer/planning/hierarchical_planner.h"

#include <cstddef>
#include <optional>

namespace me {

/// The path the robot is sent along after cycle `r`: the repositioning path when it repositions;
/// else the decided path's nodes [0, follow_end) (explore, an approach, or the way to a
/// deployment zone); else (no path) empty. `handed_off`: the aerial robot has taken over the
/// mission, and the carrier holds where it is (empty) instead of driving on to the barrier or
/// repositioning.
Path3d followedPath(const PlanResult& r, bool handed_off = false);

/// The way point `lookahead_m` along `path`: the index of its first pose at least lookahead_m of
/// path length from the first (never the first itself), else its last; none for a path of fewer
/// than two poses (the robot stands).
std::optional<std::size_t> waypointIndex(const Path3d& path, double lookahead_m);

}  // namespace me
