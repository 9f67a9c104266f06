# me_tsdf: traversability-augmented TSDF on hashed voxel blocks (paper §III-B). No ROS.
add_library(me_tsdf
  src/tsdf/layer.cpp
  src/tsdf/map_io.cpp
  src/tsdf/map_queries.cpp
  src/tsdf/map_queries_frustum.cpp
  src/tsdf/projective_integrator.cpp
  src/tsdf/range_image.cpp
  src/tsdf/ray_integrator.cpp
  src/tsdf/tsdf_integrator.cpp
  src/tsdf/tsdf_mesh.cpp
  src/tsdf/tsdf_mirror.cpp
  src/tsdf/unknown_clearing.cpp)
target_link_libraries(me_tsdf PUBLIC me_common ${OCTOMAP_LIBRARIES})
# sqrt without errno lets the projective integrator's projection loop vectorise.
target_compile_options(me_tsdf PRIVATE -fno-math-errno)

install(TARGETS me_tsdf
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

me_add_gtest(test_tsdf
  test/tsdf/test_tsdf_core.cpp
  test/tsdf/test_tsdf_io.cpp
  test/tsdf/test_tsdf_mirror.cpp
  test/tsdf/test_tsdf_world.cpp
  test/tsdf/test_unknown_clearing.cpp
  LIBS me_tsdf)

me_add_benchmark(bench_tsdf bench/bench_tsdf.cpp LIBS me_tsdf)
if(TARGET bench_tsdf)
  target_include_directories(bench_tsdf PRIVATE ${PROJECT_SOURCE_DIR}/test/tsdf)
endif()

# ROS side: trav_tsdf_node and the offline tool tsdf_integrate.
add_library(me_tsdf_ros src/ros/trav_tsdf_node.cpp)
target_link_libraries(me_tsdf_ros me_ros me_tsdf)
me_use_ros(me_tsdf_ros)

add_executable(trav_tsdf_node src/nodes/trav_tsdf_node.cpp)
target_link_libraries(trav_tsdf_node me_tsdf_ros)
me_use_ros(trav_tsdf_node)

add_executable(tsdf_integrate src/tools/tsdf_integrate.cpp)
target_link_libraries(tsdf_integrate me_tsdf_ros me_cloud_io Boost::program_options)
me_use_ros(tsdf_integrate)

install(TARGETS me_tsdf_ros trav_tsdf_node tsdf_integrate
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# The tool on the real Luminar recording and on PCD scans of an analytic world.
me_add_gtest(test_tsdf_integrate test/tsdf/test_tsdf_integrate.cpp LIBS me_tsdf)
if(TARGET test_tsdf_integrate)
  target_include_directories(test_tsdf_integrate PRIVATE ${PROJECT_SOURCE_DIR}/test/common)
endif()
if(TARGET test_tsdf_integrate)
  add_dependencies(test_tsdf_integrate tsdf_integrate)
  target_compile_definitions(test_tsdf_integrate PRIVATE
    ME_TSDF_INTEGRATE="$<TARGET_FILE:tsdf_integrate>")
endif()

if(CATKIN_ENABLE_TESTING)
  add_rostest_gtest(test_trav_tsdf_ros test/rostest/trav_tsdf.test
    test/rostest/test_trav_tsdf.cpp)
  target_link_libraries(test_trav_tsdf_ros me_tsdf_ros me_sim)
  me_use_ros(test_trav_tsdf_ros)
  add_dependencies(test_trav_tsdf_ros make_bag trav_tsdf_node)
  target_compile_definitions(test_trav_tsdf_ros PRIVATE
    ME_MAKE_BAG="$<TARGET_FILE:make_bag>" ME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # stairs_gallery through semantic_fusion_node (ONNX) and trav_tsdf_node: T^s against the truth.
  add_rostest_gtest(test_trav_tsdf_stairs_ros test/rostest/trav_tsdf_stairs.test
    test/rostest/test_trav_tsdf_stairs.cpp)
  target_link_libraries(test_trav_tsdf_stairs_ros me_tsdf_ros me_sim)
  me_use_ros(test_trav_tsdf_stairs_ros)
  add_dependencies(test_trav_tsdf_stairs_ros make_bag trav_tsdf_node semantic_fusion_node)
  target_compile_definitions(test_trav_tsdf_stairs_ros PRIVATE
    ME_MAKE_BAG="$<TARGET_FILE:make_bag>" ME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
