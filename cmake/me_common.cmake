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

me_add_benchmark(bench_polygon_raster bench/bench_polygon_raster.cpp LIBS me_common)

install(TARGETS me_common
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
