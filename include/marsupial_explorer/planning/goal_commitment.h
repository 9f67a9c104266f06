// Goal commitment: the planner re-plans every cycle on a freshly sampled graph, so two frontiers of
// about the same utility in opposite directions would make the robot turn back and forth. The goal
// it followed last cycle earns a utility bonus for any path that still ends near it (the frontier
// is still there), which the detector's explore choice and the global repositioning both add.
#pragma once

#include "marsupial_explorer/common/types.h"

#include <optional>

namespace me {

struct GoalCommitment {
  std::optional<Vec3d> goal;  //!< the end of the path followed last cycle; none: no bonus
  double bonus = 0.0;         //!< utility added to a path ending within radius_m of the goal
  double radius_m = 0.0;

  /// a path ending here still leads to the goal
  bool holds(const Vec3d& path_end) const { return goal && (path_end - *goal).norm() <= radius_m; }
  double bonusFor(const Vec3d& path_end) const { return holds(path_end) ? bonus : 0.0; }
};

}  // namespace me
