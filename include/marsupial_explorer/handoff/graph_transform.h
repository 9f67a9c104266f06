// Re-expresses a graph and a deployment zone in another frame (the aerial robot's), given the
// co-localization transform. Pure, thread-safe.
#pragma once

#include "marsupial_explorer/common/navigation_graph.h"

#include <string>

namespace me {

/// p_new = T_new_old · p_old for every node; yaw turned by the transform's heading; edges kept.
NavigationGraph transformGraph(const NavigationGraph& graph, const Transform& T_new_old,
                               const std::string& new_frame);
DeploymentZone transformZone(const DeploymentZone& zone, const Transform& T_new_old,
                             const std::string& new_frame);

}  // namespace me
