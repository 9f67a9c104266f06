// graph_visualizer_node: shows any NavigationGraph in rviz and describes it on request.
// Subscribes `graph`; publishes `graph_markers` (latched); service `~describe` (std_srvs/Trigger).
// Callbacks run on the single ROS spinner thread.
#pragma once

#include "marsupial_explorer/common/navigation_graph.h"
#include "marsupial_explorer/ros/graph_markers.h"

#include <marsupial_explorer/NavigationGraph.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <optional>

namespace me {

class GraphVisualizerNode {
 public:
  GraphVisualizerNode(ros::NodeHandle& nh, ros::NodeHandle& nh_private);

 private:
  void graphCallback(const ::marsupial_explorer::NavigationGraph::ConstPtr& msg);
  bool describe(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);

  GraphMarkerConfig config_;
  ros::Subscriber graph_sub_;
  ros::Publisher marker_pub_;
  ros::ServiceServer describe_srv_;
  std::optional<NavigationGraph> last_graph_;
  std::size_t received_ = 0;
  std::size_t rejected_ = 0;  //!< messages that did not convert (e.g. unknown level)
};

}  // namespace me
