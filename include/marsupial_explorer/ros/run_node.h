// The whole main() of a node: init, construct, spin. A ConfigError or other exception while
// constructing stops the node with a fatal log line naming the cause and a non-zero exit code.
#pragma once

#include "marsupial_explorer/common/config_check.h"

#include <ros/ros.h>

#include <exception>

namespace me {

template <typename NodeT>
int runNode(int argc, char** argv, const char* default_name) {
  ros::init(argc, argv, default_name);
  ros::NodeHandle nh;
  ros::NodeHandle nh_private("~");
  try {
    NodeT node(nh, nh_private);
    ros::spin();
  } catch (const ConfigError& e) {
    ROS_FATAL("%s: invalid configuration: %s", ros::this_node::getName().c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    ROS_FATAL("%s: %s", ros::this_node::getName().c_str(), e.what());
    return 1;
  }
  return 0;
}

}  // namespace me
