# me_ros: message conversions, parameter loading and the node classes. The only ROS-aware library.
add_library(me_ros
  src/ros/cloud_decode.cpp
  src/ros/conversions.cpp
  src/ros/diagnostics.cpp
  src/ros/graph_markers.cpp
  src/ros/graph_visualizer_node.cpp
  src/ros/param_reader.cpp)
target_link_libraries(me_ros me_common)
me_use_ros(me_ros)

add_executable(graph_visualizer_node src/nodes/graph_visualizer_node.cpp)
target_link_libraries(graph_visualizer_node me_ros)
me_use_ros(graph_visualizer_node)

me_add_gtest(test_ros_conversions test/ros/test_conversions.cpp test/ros/test_cloud_decode.cpp
  LIBS me_ros)
if(TARGET test_ros_conversions)
  me_use_ros(test_ros_conversions)
endif()
me_add_gtest(test_ros_diagnostics test/ros/test_diagnostics.cpp LIBS me_ros)
if(TARGET test_ros_diagnostics)
  me_use_ros(test_ros_diagnostics)
endif()

if(CATKIN_ENABLE_TESTING)
  add_rostest_gtest(test_graph_visualizer_ros test/rostest/graph_visualizer.test
    test/rostest/test_graph_visualizer.cpp)
  target_link_libraries(test_graph_visualizer_ros me_ros)
  me_use_ros(test_graph_visualizer_ros)
  add_rostest_gtest(test_param_reader_ros test/rostest/param_reader.test
    test/rostest/test_param_reader.cpp)
  target_link_libraries(test_param_reader_ros me_ros)
  me_use_ros(test_param_reader_ros)
endif()

install(TARGETS me_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS graph_visualizer_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
