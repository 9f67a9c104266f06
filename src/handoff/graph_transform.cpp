#include "marsupial_explorer/handoff/graph_transform.h"

#include "marsupial_explorer/common/transform.h"

namespace me {

NavigationGraph transformGraph(const NavigationGraph& graph, const Transform& T_new_old,
                               const std::string& new_frame) {
  NavigationGraph out = graph;
  out.header.frame_id = new_frame;
  const double dyaw = yawOf(T_new_old);
  for (auto& n : out.nodes) {
    n.position = T_new_old * n.position;
    n.yaw = wrapAngle(n.yaw + dyaw);
  }
  return out;
}

DeploymentZone transformZone(const DeploymentZone& zone, const Transform& T_new_old,
                             const std::string& new_frame) {
  DeploymentZone out = zone;
  out.header.frame_id = new_frame;
  out.position = T_new_old * zone.position;
  out.orientation = Quatd(T_new_old.linear()) * zone.orientation;
  out.orientation.normalize();
  return out;
}

}  // namespace me
