// A candidate path with everything the deployment decision needs (EvaluatedPath), and path
// lengths along it. Shared by the zone placement, the approach policy and the deploy decision.
// Thread-safe (plain values).
#pragma once

#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/planning/confidence.h"
#include "marsupial_explorer/planning/dtw.h"
#include "marsupial_explorer/planning/floor_along_path.h"

#include <limits>
#include <vector>

namespace me {

/// A candidate path Π with everything the decision needs, root first.
struct EvaluatedPath {
  std::vector<NodeId> node_ids;
  Path3d positions;
  std::vector<double> node_confidence;  //!< C(n) per node (eq. 6)
  std::vector<double> node_gain;        //!< Φ(n) per node (eq. 5)
  std::vector<bool> is_frontier;        //!< Φ(n) > Φ_min per node
  //! per node: the fraction of its footprint's terrain cells with no value. 1: T^g is unknown
  //! (e.g. an unobserved pit floor, or beyond the elevation map), and C comes from the unknown
  //! values. Empty: all mapped (aerial, tests).
  std::vector<double> terrain_unknown_fraction;
  //! where the floor under the path ends (floorEndAlong, the observed-floor rule: a drop, a rise,
  //! unobserved floor); at_m +infinity: it does not, or it is not known (aerial, tests)
  FloorEnd floor_end;
  //! the robot may be sent along the path up to this path length from the root [m]
  //! (drivableLength: the floor's end less the rule's clearance); +infinity: all of it
  double drivable_m = std::numeric_limits<double>::infinity();
  //! the first node whose footprint reaches the floor's end, or kNoNode: an observed end (drop,
  //! rise) makes it a critical node (T^g 0, as stairs); an unobserved one is a barrier only where
  //! the robot cannot get nearer to look (approach_policy.h)
  std::size_t floor_barrier = kNoNode;
  //! the path's last node when its frontier is an opening overhead only the aerial robot can
  //! explore (a shaft; overhead_opening.h), or kNoNode: a critical node (T^g 0, as stairs)
  std::size_t overhead_barrier = kNoNode;
  static constexpr std::size_t kNoNode = std::numeric_limits<std::size_t>::max();
  double length_m = 0.0;
  PathConfidence confidence;  //!< Π_C (eq. 7)
};

/// The length of p's segment from node k to node k + 1 [m] (0 for the last node).
inline double segmentLength(const EvaluatedPath& p, std::size_t k) {
  return k + 1 < p.positions.size() ? (p.positions[k + 1] - p.positions[k]).norm() : 0.0;
}

/// The path length from p's root to node `index` [m].
inline double lengthTo(const EvaluatedPath& p, std::size_t index) {
  double len = 0.0;
  for (std::size_t k = 0; k < index; ++k) len += segmentLength(p, k);
  return len;
}

}  // namespace me
