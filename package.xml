<?xml version="1.0"?>
<package format="3">
  <name>marsupial_explorer</name>
  <version>0.1.0</version>
  <description>
    Terrain-aware hierarchical-graph exploration for marsupial ground-aerial robot teams:
    elevation and semantic traversability, a traversability-augmented TSDF, a hierarchical
    graph planner that finds aerial deployment zones, and ground-to-aerial graph handoff.
  </description>
  <maintainer email="maintainers@marsupial-explorer.invalid">marsupial_explorer maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>rosbag</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>tf2_sensor_msgs</depend>
  <depend>pcl_conversions</depend>
  <depend>cv_bridge</depend>
  <depend>image_transport</depend>
  <depend>message_filters</depend>
  <depend>topic_tools</depend>
  <exec_depend>rviz</exec_depend>

  <depend>eigen</depend>
  <depend>boost</depend>
  <depend>libpcl-all-dev</depend>
  <depend>libopencv-dev</depend>
  <depend>octomap</depend>
  <depend>yaml-cpp</depend>
  <build_depend>nlohmann-json-dev</build_depend>

  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>

  <export>
  </export>
</package>
