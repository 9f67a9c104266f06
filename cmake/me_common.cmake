# me_common: shared core types, transforms, config checks, timing, polygon rasterization, atomic
# file writes and bounded file reads. No ROS.
add_library(me_common
  src/common/atomic_file.cpp
  src/common/colormap.cpp
  src/common/config_check.cpp
  src/common/file_read.cpp
  src/common/navigation_graph.cpp
  src/common/polygon_raster.cpp
  src/common/scoped_timer.cpp
  src/common/terrain_class.cpp
  src/common/transform.cpp
  src/common/traversability_grid.cpp)
target_link_libraries(me_common PUBLIC Eigen3::Eigen)

me_add_gtest(test_common
  test/common/test_atomic_file.cpp
  test/common/test_file_read.cpp
  test/common/test_polygon_raster.cpp
  test/common/test_config_check.cpp
  test/common/test_transform.cpp
  test/common/test_navigation_graph.cpp
  test/common/test_segment_geometry.cpp
  LIBS me_common)

# me_cloud_io: the one loader of cloud files (PCD, PLY, KITTI .bin) for every tool. No ROS; PCL
# (lzf only) in pcd_file.cpp.
add_library(me_cloud_io
  src/common/cloud_file.cpp
  src/common/pcd_file.cpp
  src/common/ply_file.cpp)
target_link_libraries(me_cloud_io PUBLIC me_common PRIVATE ${PCL_IO_LIBRARIES})
target_include_directories(me_cloud_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

me_add_gtest(test_cloud_file test/common/test_cloud_file.cpp LIBS me_cloud_io ${PCL_IO_LIBRARIES})
if(TARGET test_cloud_file)
  target_include_directories(test_cloud_file SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
endif()

me_add_benchmark(bench_polygon_raster bench/bench_polygon_raster.cpp LIBS me_common)

install(TARGETS me_cloud_io me_common
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
