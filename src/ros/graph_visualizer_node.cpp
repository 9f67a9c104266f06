#include "marsupial_explorer/ros/graph_visualizer_node.h"

#include "marsupial_explorer/ros/conversions.h"
#include "marsupial_explorer/ros/param_reader.h"

#include <visualization_msgs/MarkerArray.h>

namespace me {

GraphVisualizerNode::GraphVisualizerNode(ros::NodeHandle& nh, ros::NodeHandle& nh_private) {
  ParamReader params(nh_private);
  params.optional("node_scale_m", &config_.node_scale_m)
      .optional("frontier_scale_m", &config_.frontier_scale_m)
      .optional("edge_width_m", &config_.edge_width_m)
      .optional("marker_lifetime_s", &config_.marker_lifetime_s);
  config_.validate();
  params.rejectUnknown();

  marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("graph_markers", 1, true);
  graph_sub_ = nh.subscribe("graph", 5, &GraphVisualizerNode::graphCallback, this);
  describe_srv_ = nh_private.advertiseService("describe", &GraphVisualizerNode::describe, this);
}

void GraphVisualizerNode::graphCallback(
    const ::marsupial_explorer::NavigationGraph::ConstPtr& msg) {
  ++received_;
  try {
    last_graph_ = fromMsg(*msg);
  } catch (const std::invalid_argument& e) {
    ++rejected_;
    ROS_ERROR_THROTTLE(5.0, "dropped graph %zu (%zu dropped so far): %s", received_, rejected_,
                       e.what());
    return;
  }
  const GraphSummary summary = summarizeGraph(*last_graph_);
  if (!summary.wellFormed()) {
    ROS_WARN_THROTTLE(5.0, "graph %s", summary.describe(last_graph_->level).c_str());
  }
  marker_pub_.publish(toMarkers(*last_graph_, config_));
}

bool GraphVisualizerNode::describe(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  if (!last_graph_) {
    res.success = false;
    res.message = "no graph received yet (" + std::to_string(rejected_) + " dropped)";
    return true;
  }
  const GraphSummary summary = summarizeGraph(*last_graph_);
  res.success = summary.wellFormed();
  res.message = summary.describe(last_graph_->level) + "; received " + std::to_string(received_) +
                ", dropped " + std::to_string(rejected_);
  return true;
}

}  // namespace me
