# me_semantics: terrain segmentation backends, normals from depth, T^s decay, LiDAR projection
# (paper §III-B). No ROS. OpenCV (core imgproc dnn) and yaml-cpp; cloud files through me_cloud_io.
add_library(me_semantics
  src/semantics/calibration_io.cpp
  src/semantics/camera_model.cpp
  src/semantics/label_image_segmenter.cpp
  src/semantics/normal_estimator.cpp
  src/semantics/onnx_segmenter.cpp
  src/semantics/point_cloud_io.cpp
  src/semantics/semantic_fusion.cpp
  src/semantics/semantic_projector.cpp
  src/semantics/traversability_decay.cpp)
target_link_libraries(me_semantics PUBLIC me_common me_cloud_io ${OpenCV_LIBS} PRIVATE yaml-cpp)

me_add_gtest(test_semantics
  test/semantics/test_calibration_io.cpp
  test/semantics/test_normal_estimator.cpp
  test/semantics/test_segmenters.cpp
  test/semantics/test_semantic_projector.cpp
  test/semantics/test_traversability_decay.cpp
  LIBS me_semantics)

# ROS side: semantic_fusion_node.
add_library(me_semantics_ros
  src/ros/semantic_conversions.cpp
  src/ros/semantic_fusion_node.cpp)
target_link_libraries(me_semantics_ros me_ros me_semantics)
me_use_ros(me_semantics_ros)

add_executable(semantic_fusion_node src/nodes/semantic_fusion_node.cpp)
target_link_libraries(semantic_fusion_node me_semantics_ros)
me_use_ros(semantic_fusion_node)

me_add_gtest(test_semantics_ros test/semantics/test_semantic_ros_conversions.cpp
  LIBS me_semantics_ros)
if(TARGET test_semantics_ros)
  me_use_ros(test_semantics_ros)
endif()

install(TARGETS me_semantics me_semantics_ros semantic_fusion_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  add_rostest_gtest(test_semantic_fusion_ros test/rostest/semantic_fusion.test
    test/rostest/test_semantic_fusion.cpp)
  target_compile_definitions(test_semantic_fusion_ros PRIVATE
    ME_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data/real")
  target_link_libraries(test_semantic_fusion_ros me_ros)
  me_use_ros(test_semantic_fusion_ros)
endif()

# Offline tool (no ROS).
add_executable(semantic_project src/tools/semantic_project.cpp)
target_link_libraries(semantic_project me_semantics)
install(TARGETS semantic_project RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
me_add_gtest(test_semantic_project test/semantics/test_semantic_project.cpp LIBS me_semantics)
if(TARGET test_semantic_project)
  target_include_directories(test_semantic_project PRIVATE ${PROJECT_SOURCE_DIR}/test/common)
  target_compile_definitions(test_semantic_project PRIVATE
    ME_SEMANTIC_PROJECT="$<TARGET_FILE:semantic_project>")
  add_dependencies(test_semantic_project semantic_project)
endif()

me_add_benchmark(bench_semantics bench/bench_semantics.cpp LIBS me_semantics ${PCL_LIBRARIES})
if(TARGET bench_semantics)
  target_include_directories(bench_semantics SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(bench_semantics PRIVATE ME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Simulated data for the segmentation network (needs the simulator, issue "Synthetic worlds").
if(TARGET me_sim)
  add_executable(semantic_render_dataset test/semantics/render_segmenter_dataset.cpp)
  target_link_libraries(semantic_render_dataset me_sim ${OpenCV_LIBS})
  install(TARGETS semantic_render_dataset RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  target_include_directories(semantic_render_dataset SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()
# The shipped network on held-out simulated images, and the whole chain on mixed_terrain.
if(TARGET me_sim AND EXISTS "${PROJECT_SOURCE_DIR}/models/terrain_segmenter.onnx")
  me_add_gtest(test_semantics_sim
    test/semantics/test_shipped_segmenter.cpp
    test/semantics/test_simulated_traversability.cpp
    LIBS me_semantics me_sim)
endif()
