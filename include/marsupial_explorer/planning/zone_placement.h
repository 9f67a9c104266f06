// Where a deployment zone may stand on a candidate path, and where an approach to an unobserved
// barrier ends (the same place): the node the robot cannot drive past (the barrier), and the last
// node before it on mapped terrain, a setback before the barrier and within the path's drivable
// length (docs/graph_planner_node.md). Thread-safe (pure).
#pragma once

#include "marsupial_explorer/planning/evaluated_path.h"

#include <cstddef>

namespace me {

/// Parameters `deployment/zone_setback_m` and `deployment/zone_max_unknown`.
struct ZonePlacementConfig {
  //! the zone (and an approach's end) keeps at least this much path before the first critical
  //! node [m], >= 0: that node's footprint holds the barrier's edge anywhere within half its
  //! length, and the robot parked at the zone needs its own half length and clearance from it
  double setback_m = 0.5;
  //! the zone's footprint has at most this fraction of unmapped terrain cells, in [0, 1]: a node
  //! half over the unseen floor below a pit's rim reads as drivable from its rim half, and its
  //! height is filled in from the rim, so the robot would be sent over the edge
  double max_unknown = 1.0;
  //! throws ConfigError naming the parameter as the YAML does (zone_setback_m, zone_max_unknown)
  void validate() const;
};

/// The node the robot cannot drive past on p: its first critical node if p is penalized, else
/// the node at which its floor ends (EvaluatedPath::floor_barrier), else EvaluatedPath::kNoNode.
std::size_t barrierIndex(const EvaluatedPath& p);

/// Node k's terrain is mapped: some of its footprint's cells have a value (T^g is finite), and at
/// most `max_unknown` of them have none. Nodes without a fraction (none given) are mapped.
bool mappedEnough(const EvaluatedPath& p, std::size_t k, double max_unknown);

/// The zone for `barrier` (> 0 for any but the root): the last node before it whose terrain is
/// mapped (mappedEnough with config.max_unknown), that is at least config.setback_m of path
/// before it and within p's drivable length (the observed-floor rule), else the root (0).
std::size_t lastMappedBeforeBarrier(const EvaluatedPath& p, std::size_t barrier,
                                    const ZonePlacementConfig& config);

/// How near to `barrier` the robot can drive along p: the last node before it that is at least
/// config.setback_m of path before it and within p's drivable length, mapped or not, else the
/// root. The floor rule decides what may be driven; a node it allows whose own cells are
/// unmapped (the LiDAR's blind ring around a robot that has not moved yet) is still a nearer
/// look, though not a zone.
std::size_t nearestDrivableBeforeBarrier(const EvaluatedPath& p, std::size_t barrier,
                                         const ZonePlacementConfig& config);

}  // namespace me
