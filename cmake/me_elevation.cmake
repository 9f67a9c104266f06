# me_elevation: robot-centric elevation map, terrain risk and footprint queries (paper §III-A).
# ROS-free; yaml-cpp only in elevation_params.cpp (cloud files: me_cloud_io).
add_library(me_elevation
  src/elevation/cloud_map.cpp
  src/elevation/elevation_map.cpp
  src/elevation/elevation_map_io.cpp
  src/elevation/elevation_params.cpp
  src/elevation/footprint_query.cpp
  src/elevation/terrain_risk.cpp
  src/elevation/terrain_risk_naive.cpp)
target_link_libraries(me_elevation PUBLIC me_common PRIVATE yaml-cpp)

install(TARGETS me_elevation
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

me_add_gtest(test_elevation
  test/elevation/test_elevation_map.cpp
  test/elevation/test_elevation_params.cpp
  test/elevation/test_footprint_query.cpp
  test/elevation/test_terrain_risk.cpp
  LIBS me_elevation)
me_add_gtest(test_elevation_real_data test/elevation/test_elevation_real_data.cpp
  LIBS me_elevation me_cloud_io)

# Offline tool (no roscore): cloud file -> grid layers as PCD + PNG.
add_executable(terrain_risk src/tools/terrain_risk.cpp)
target_link_libraries(terrain_risk me_elevation me_cloud_io ${PCL_LIBRARIES} ${OpenCV_LIBS}
  Boost::program_options)
target_include_directories(terrain_risk SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
install(TARGETS terrain_risk RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
me_add_gtest(test_terrain_risk_tool test/elevation/test_terrain_risk_tool.cpp LIBS me_common)
if(TARGET test_terrain_risk_tool)
  add_dependencies(test_terrain_risk_tool terrain_risk)
  target_include_directories(test_terrain_risk_tool PRIVATE ${PROJECT_SOURCE_DIR}/test/common)
  target_compile_definitions(test_terrain_risk_tool PRIVATE
    ME_TERRAIN_RISK="$<TARGET_FILE:terrain_risk>")
endif()
me_add_gtest(test_terrain_risk_output test/elevation/test_terrain_risk_output.cpp)
if(TARGET test_terrain_risk_output)
  add_dependencies(test_terrain_risk_output terrain_risk)
  target_compile_definitions(test_terrain_risk_output PRIVATE
    ME_TERRAIN_RISK="$<TARGET_FILE:terrain_risk>")
endif()

# ROS side: the node class, its conversions and the executable.
add_library(me_elevation_ros
  src/ros/elevation_conversions.cpp
  src/ros/elevation_mapping_node.cpp)
target_link_libraries(me_elevation_ros me_ros me_elevation)
me_use_ros(me_elevation_ros)

add_executable(elevation_mapping_node src/nodes/elevation_mapping_node.cpp)
target_link_libraries(elevation_mapping_node me_elevation_ros)
me_use_ros(elevation_mapping_node)
install(TARGETS me_elevation_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS elevation_mapping_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

me_add_benchmark(bench_elevation bench/bench_elevation.cpp LIBS me_elevation ${PCL_LIBRARIES})
if(TARGET bench_elevation)
  target_include_directories(bench_elevation SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
endif()

if(CATKIN_ENABLE_TESTING)
  add_rostest_gtest(test_elevation_mapping_ros test/rostest/elevation_mapping.test
    test/rostest/test_elevation_mapping.cpp)
  target_link_libraries(test_elevation_mapping_ros me_elevation_ros)
  target_compile_definitions(test_elevation_mapping_ros PRIVATE
    ME_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data/real")
  me_use_ros(test_elevation_mapping_ros)
endif()

me_add_gtest(test_elevation_conversions test/rostest/test_elevation_conversions.cpp
  LIBS me_elevation_ros)
if(TARGET test_elevation_conversions)
  me_use_ros(test_elevation_conversions)
endif()

# The map on simulated bags (make_bag's writer, read back with rosbag) against the simulator's
# ground truth: needs the sim module's ROS side.
if(TARGET me_sim_ros)
  me_add_gtest(test_elevation_sim test/elevation/test_elevation_sim.cpp
    LIBS me_elevation_ros me_sim_ros)
  if(TARGET test_elevation_sim)
    me_use_ros(test_elevation_sim)
  endif()
endif()
