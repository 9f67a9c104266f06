cmake_minimum_required(VERSION 3.16)
project(marsupial_explorer)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# scripts/ holds the developer scripts (setup, build, test): they work on the source tree and are
# not part of an installed package. catkin's include paths go to the ROS targets only
# (me_use_ros below), never to the ROS-free core libraries.
#catkin_lint: ignore uninstalled_script
#catkin_lint: ignore unused_catkin_include_dirs
find_package(catkin REQUIRED COMPONENTS
  cv_bridge
  diagnostic_msgs
  geometry_msgs
  image_transport
  message_filters
  message_generation
  nav_msgs
  pcl_conversions
  rosbag
  roscpp
  sensor_msgs
  std_msgs
  std_srvs
  tf2
  tf2_eigen
  tf2_ros
  tf2_sensor_msgs
  topic_tools
  visualization_msgs)
find_package(Eigen3 REQUIRED)
find_package(Boost REQUIRED COMPONENTS filesystem program_options)
find_package(yaml-cpp REQUIRED)
find_package(PCL REQUIRED COMPONENTS common io kdtree features registration)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs dnn)
find_package(octomap REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)  # metrics.json (evaluation)

add_message_files(FILES
  CandidatePath.msg
  CandidatePathArray.msg
  DeploymentZone.msg
  GraphEdge.msg
  GraphNode.msg
  HandoffLog.msg
  NavigationGraph.msg
  TraversabilityGrid.msg
  VoxelBlock.msg
  VoxelBlockArray.msg)
add_service_files(FILES
  Colocalize.srv
  HandoffGraph.srv
  LoadMap.srv
  QueryFootprint.srv
  SaveMap.srv)
generate_messages(DEPENDENCIES geometry_msgs sensor_msgs std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES me_common me_ros
  CATKIN_DEPENDS
    cv_bridge diagnostic_msgs geometry_msgs image_transport message_filters message_runtime
    nav_msgs pcl_conversions rosbag roscpp sensor_msgs std_msgs std_srvs tf2 tf2_eigen tf2_ros
    tf2_sensor_msgs topic_tools visualization_msgs
  DEPENDS Boost EIGEN3)

# Core libraries (no ROS) see only include/ and Eigen; ROS targets add catkin's paths with
# me_use_ros(<target>), so a ROS header in core code fails to compile as well as the CI check.
include_directories(include)
# OpenCV and OctoMap headers appear in the semantics and TSDF public headers.
include_directories(SYSTEM ${OpenCV_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
function(me_use_ros target)
  target_include_directories(${target} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${target} ${catkin_LIBRARIES})
  add_dependencies(${target} ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})
endfunction()

# One file per library target: cmake/<target>.cmake (sources, tests, benchmarks, tools).
include(cmake/testing.cmake)
include(cmake/me_common.cmake)
include(cmake/me_ros.cmake)
# Core modules, one cmake file each (OPTIONAL: a module not written yet is skipped).
foreach(module sim elevation semantics tsdf planning handoff mission evaluation)
  include(cmake/me_${module}.cmake OPTIONAL)
endforeach()

# Fault tests: malformed and mutated messages for the nodes of every module
# (node_faults.test), a TSDF node killed mid-run and respawned from its autosave
# (tsdf_restart.test); the libFuzzer harnesses of test/fuzz are built by scripts/fuzz.
if(CATKIN_ENABLE_TESTING)
  add_rostest(test/rostest/node_faults.test DEPENDENCIES elevation_mapping_node
    semantic_fusion_node trav_tsdf_node graph_planner_node graph_handoff_node
    ${PROJECT_NAME}_generate_messages_py)
  add_rostest(test/rostest/tsdf_restart.test DEPENDENCIES trav_tsdf_node
    ${PROJECT_NAME}_generate_messages_py)
  # A misspelled key in a shipped config: every node exits 2 naming it.
  add_rostest(test/rostest/param_typos.test DEPENDENCIES elevation_mapping_node
    semantic_fusion_node trav_tsdf_node graph_planner_node graph_handoff_node
    graph_visualizer_node mission_sim_node mission_evaluator_node)
endif()

install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
