# me_handoff: ground-to-aerial handoff core (paper §IV-B): validation, idempotent registry, frame
# transforms, scan co-localization (PCL). No ROS.
add_library(me_handoff
  src/handoff/correspondence_ransac.cpp
  src/handoff/graph_transform.cpp
  src/handoff/handoff_registry.cpp
  src/handoff/handoff_validation.cpp
  src/handoff/scan_colocalizer.cpp)
target_link_libraries(me_handoff PUBLIC me_common PRIVATE ${PCL_LIBRARIES})
target_include_directories(me_handoff SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(me_handoff PRIVATE ${PCL_DEFINITIONS})

me_add_gtest(test_handoff
  test/handoff/test_correspondence_ransac.cpp
  test/handoff/test_handoff_validation.cpp
  LIBS me_handoff)
me_add_gtest(test_scan_colocalizer test/handoff/test_scan_colocalizer.cpp LIBS me_handoff)
if(TARGET test_scan_colocalizer)
  me_use_ros(test_scan_colocalizer)
endif()
# Both robots' scans ray-cast in the simulated worlds (me_sim): the issue's 20-case bound.
if(TARGET me_sim)
  me_add_gtest(test_colocalize_sim test/handoff/test_colocalize_sim.cpp
    LIBS me_handoff me_sim yaml-cpp)
endif()

# Offline tool (no roscore): two scan files -> T_target_source, fitness, time.
add_executable(colocalize src/tools/colocalize.cpp)
target_link_libraries(colocalize me_handoff me_cloud_io Boost::program_options)
me_add_gtest(test_colocalize_tool test/handoff/test_colocalize_tool.cpp LIBS me_common)
if(TARGET test_colocalize_tool)
  target_include_directories(test_colocalize_tool PRIVATE ${PROJECT_SOURCE_DIR}/test/common)
  me_use_ros(test_colocalize_tool)
  add_dependencies(test_colocalize_tool colocalize)
  target_compile_definitions(test_colocalize_tool PRIVATE
    ME_COLOCALIZE_TOOL="$<TARGET_FILE:colocalize>")
endif()

# ROS side: the aerial graph_handoff_node.
add_library(me_handoff_ros src/ros/graph_handoff_node.cpp)
target_link_libraries(me_handoff_ros me_ros me_handoff)
me_use_ros(me_handoff_ros)
add_executable(graph_handoff_node src/nodes/graph_handoff_node.cpp)
target_link_libraries(graph_handoff_node me_handoff_ros)
me_use_ros(graph_handoff_node)
if(CATKIN_ENABLE_TESTING)
  add_rostest_gtest(test_graph_handoff_ros test/rostest/graph_handoff.test
    test/rostest/test_graph_handoff.cpp)
  target_link_libraries(test_graph_handoff_ros me_common)
  target_include_directories(test_graph_handoff_ros PRIVATE ${PROJECT_SOURCE_DIR}/test/handoff)
  target_compile_definitions(test_graph_handoff_ros PRIVATE
    ME_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data/real")
  me_use_ros(test_graph_handoff_ros)
  add_dependencies(test_graph_handoff_ros graph_handoff_node)
  add_rostest(test/rostest/graph_handoff_sim_time.test DEPENDENCIES test_graph_handoff_ros)
endif()

# The mission over two namespaces (ground.launch + aerial.launch on a stairs_gallery bag, deployment
# -> handoff -> aerial frontiers beyond the barrier, ~55 s).
if(CATKIN_ENABLE_TESTING AND TARGET me_sim_ros AND TARGET graph_planner_node)
  add_rostest_gtest(test_mission_handoff_ros test/rostest/mission_handoff.test
    test/rostest/test_mission_handoff.cpp)
  target_link_libraries(test_mission_handoff_ros me_sim_ros)
  target_compile_definitions(test_mission_handoff_ros PRIVATE ME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  me_use_ros(test_mission_handoff_ros)
  add_dependencies(test_mission_handoff_ros graph_handoff_node graph_planner_node trav_tsdf_node
    elevation_mapping_node semantic_fusion_node)
endif()

# Two hosts in two network namespaces, one master, the link cut during a handoff (needs root:
# skipped otherwise). The binary is also the ground-side program it starts in a namespace.
if(TARGET me_planning_ros)
  me_add_gtest(test_link_cut test/handoff/test_link_cut.cpp LIBS me_planning_ros)
  if(TARGET test_link_cut)
    me_use_ros(test_link_cut)
    add_dependencies(test_link_cut graph_handoff_node)
    target_compile_definitions(test_link_cut PRIVATE
      ME_GRAPH_HANDOFF_NODE="$<TARGET_FILE:graph_handoff_node>")
  endif()
endif()

# Every launch file (ground.launch, aerial.launch included) is roslaunch-checked by scripts/check.

install(TARGETS me_handoff me_handoff_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS colocalize graph_handoff_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Benchmark: ScanColocalizer on a real scan vs the first implementation (docs/bench_handoff.md).
me_add_benchmark(bench_handoff bench/bench_handoff.cpp LIBS me_handoff ${PCL_LIBRARIES})
if(TARGET bench_handoff)
  target_include_directories(bench_handoff PRIVATE ${PROJECT_SOURCE_DIR}/test/handoff)
  target_include_directories(bench_handoff SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(bench_handoff PRIVATE ${PCL_DEFINITIONS}
    ME_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data/real")
  me_use_ros(bench_handoff)
endif()
