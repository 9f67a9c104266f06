# me_planning: the hierarchical graph planner's core (paper §III-C). No ROS.
add_library(me_planning
  src/planning/approach_policy.cpp
  src/planning/confidence.cpp
  src/planning/deployment_detector.cpp
  src/planning/dtw.cpp
  src/planning/floor_along_path.cpp
  src/planning/followed_path.cpp
  src/planning/gain_evaluator.cpp
  src/planning/global_graph.cpp
  src/planning/graph_search.cpp
  src/planning/hierarchical_planner.cpp
  src/planning/indexed_graph.cpp
  src/planning/local_graph.cpp
  src/planning/overhead_opening.cpp
  src/planning/path_clustering.cpp
  src/planning/point_index.cpp
  src/planning/stall_monitor.cpp
  src/planning/unified_graph.cpp
  src/planning/volumetric_gain.cpp
  src/planning/zone_placement.cpp)
target_link_libraries(me_planning PUBLIC me_common)

me_add_gtest(test_planning
  test/planning/test_graph_search.cpp
  test/planning/test_dtw_clustering.cpp
  test/planning/test_confidence_gain.cpp
  test/planning/test_deployment_detector.cpp
  test/planning/test_deployment_parts.cpp
  test/planning/test_floor_along_path.cpp
  test/planning/test_hierarchical_planner.cpp
  test/planning/test_global_graph.cpp
  test/planning/test_local_graph.cpp
  test/planning/test_point_index.cpp
  test/planning/test_stall_monitor.cpp
  LIBS me_planning)

install(TARGETS me_planning
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

# The planner's map adapters over the elevation grid and the TSDF (both ROS-free).
if(TARGET me_elevation AND TARGET me_tsdf)
  add_library(me_planning_maps
    src/planning/floor_rise_index.cpp
    src/planning/grid_terrain_map.cpp
    src/planning/tsdf_volumetric_map.cpp)
  target_link_libraries(me_planning_maps PUBLIC me_planning me_elevation me_tsdf
    PRIVATE ${OpenCV_LIBS})
  target_include_directories(me_planning_maps SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  install(TARGETS me_planning_maps
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
  me_add_gtest(test_planning_maps test/planning/test_map_adapters.cpp
    test/planning/test_floor_clearance.cpp test/planning/test_overhead_opening.cpp
    LIBS me_planning_maps)
  # The planner on maps built from simulated scans (the shipped and generated worlds, 10 seeds each).
  if(TARGET me_sim)
    me_add_gtest(test_planner_sim test/planning/test_planner_sim.cpp LIBS me_planning_maps me_sim)
  endif()
  me_add_benchmark(bench_planning bench/bench_planning.cpp LIBS me_planning_maps)
  if(TARGET bench_planning)
    target_include_directories(bench_planning PRIVATE ${PROJECT_SOURCE_DIR}/test/planning)
  endif()
endif()

# ROS side: graph_planner_node (needs the map adapters).
if(TARGET me_planning_maps)
  add_library(me_planning_ros
    src/ros/graph_planner_node.cpp
    src/ros/handoff_client.cpp
    src/ros/planner_params.cpp)
  target_link_libraries(me_planning_ros me_ros me_planning_maps)
  me_use_ros(me_planning_ros)
  add_executable(graph_planner_node src/nodes/graph_planner_node.cpp)
  target_link_libraries(graph_planner_node me_planning_ros)
  me_use_ros(graph_planner_node)
  install(TARGETS graph_planner_node me_planning_ros
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  if(CATKIN_ENABLE_TESTING)
    add_rostest_gtest(test_graph_planner_ros test/rostest/graph_planner.test
      test/rostest/test_graph_planner.cpp)
    target_link_libraries(test_graph_planner_ros me_ros me_planning_maps)
    target_include_directories(test_graph_planner_ros PRIVATE ${PROJECT_SOURCE_DIR}/test/planning)
    me_use_ros(test_graph_planner_ros)
  endif()
endif()
