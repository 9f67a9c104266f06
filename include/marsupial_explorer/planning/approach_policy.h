// When the ground robot drives nearer to a barrier instead of deploying at it: a barrier must be
// observed (docs/planner_tuning.md, "A barrier must be observed"). A critical node whose T^g is
// unknown (beyond the elevation map) has its C from the unknown values and the few voxels seen
// there, e.g. a wall's column seen at a distance (a false zone); the robot approaches it along
// the path to the zone before it (zone_placement.h) to look, unless it is as near as it can get.
// Thread-safe (pure).
#pragma once

#include "marsupial_explorer/planning/evaluated_path.h"
#include "marsupial_explorer/planning/zone_placement.h"

#include <cstddef>
#include <optional>

namespace me {

/// Parameters `deployment/approach_unobserved` and `deployment/approach_min_m`.
struct ApproachPolicyConfig {
  //! approach unobserved barriers instead of deploying along them at once. An approach is taken
  //! when no path is confident; once the robot is on it, it competes with the confident paths on
  //! their utility (DeploymentDetector: with the path's unpenalized mean C as its Π_C, the
  //! frontier gain beyond the barrier as its Φ, and the goal commitment)
  bool unobserved = true;
  //! the robot cannot get a better look at a barrier (or at the floor's end of a confident path)
  //! when the node it can drive to is nearer than this along the path [m], >= 0: the terrain
  //! there cannot be observed, and it may deploy
  double min_m = 1.0;
  //! throws ConfigError naming the parameter as the YAML does (approach_min_m)
  void validate() const;
};

/// The barrier node's terrain is observed: its T^g is finite there, or the floor ends there at
/// an observed drop or rise, or it is an opening overhead (observed in the volumetric map).
bool barrierObserved(const EvaluatedPath& p, std::size_t barrier);

/// p's barrier node (`barrier`) is unobserved and the robot can get nearer: the nearest node
/// before it that the robot may drive to (nearestDrivableBeforeBarrier with `zone`) is at least
/// config.min_m along p. Then it approaches, it does not deploy. Asked of the drivable part, not
/// of the zone (the last mapped node): at a start the nodes in the LiDAR's blind ring are
/// unmapped, and a zone walked back to the root read "as near as it can get" (held-out 2055).
/// Always false with config.unobserved off.
bool mustApproach(const EvaluatedPath& p, std::size_t barrier, const ZonePlacementConfig& zone,
                  const ApproachPolicyConfig& config);

/// The approach along p: p is penalized, and its first critical node is a barrier the robot must
/// approach (mustApproach); the index of the approach's last node (the nearest drivable node
/// before that node, nearestDrivableBeforeBarrier with `zone`), else none. Whether the
/// frontiers beyond are worth it is the deploy decision's (phi_deploy).
std::optional<std::size_t> approachEnd(const EvaluatedPath& p, const ApproachPolicyConfig& config,
                                       const ZonePlacementConfig& zone);

/// p is driven only to its drivable part, nodes [0, end) with end < its node count, and the last
/// of them is nearer than config.min_m along p: the robot is as near as it gets to its floor's
/// end (unobserved floor), which is then a barrier, not a path to follow. Independent of
/// config.unobserved.
bool noNearerLook(const EvaluatedPath& p, std::size_t end, const ApproachPolicyConfig& config);

}  // namespace me
