// The unified graph handed to the aerial robot at a deployment zone (paper §IV-B): the candidate
// path from the robot to the barrier and beyond to its frontiers, plus every still-valid global
// frontier, connected, in the ground robot's map frame. Pure function, thread-safe.
#pragma once

#include "marsupial_explorer/common/navigation_graph.h"
#include "marsupial_explorer/planning/deployment_detector.h"
#include "marsupial_explorer/planning/global_graph.h"

namespace me {

/// Nodes: the deployment path's nodes (with their gains, confidences and frontier flags) and the
/// global graph's trajectory and frontiers; edges: the path's chain, the trajectory chain, each
/// global frontier to its nearest trajectory node, and the path's root to the nearest trajectory
/// node. Level UNIFIED. Throws std::invalid_argument when `path` is empty.
NavigationGraph buildUnifiedGraph(const EvaluatedPath& path, const GlobalGraph& global,
                                  const Header& header);

}  // namespace me
