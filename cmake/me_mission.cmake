# me_mission: the closed-loop mission simulation core: the Husky and drone drivers on a
# simulated world's ground truth. No ROS. The node mission_sim_node publishes their sensors.
add_library(me_mission
  src/mission/aerial_driver.cpp
  src/mission/ground_driver.cpp
  src/mission/traversal_check.cpp)
target_link_libraries(me_mission PUBLIC me_sim me_common)

me_add_gtest(test_mission
  test/mission/test_aerial_driver.cpp
  test/mission/test_ground_driver.cpp
  LIBS me_mission)

install(TARGETS me_mission
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

# ROS side: mission_sim_node (both robots' sensors, odometry, TF and /clock).
if(TARGET me_sim_ros)
  add_library(me_mission_ros src/ros/mission_sim_node.cpp)
  target_link_libraries(me_mission_ros me_sim_ros me_mission)
  me_use_ros(me_mission_ros)
  add_executable(mission_sim_node src/nodes/mission_sim_node.cpp)
  target_link_libraries(mission_sim_node me_mission_ros)
  me_use_ros(mission_sim_node)
  target_compile_definitions(me_mission_ros PRIVATE
    ME_WORLDS_DIR="${PROJECT_SOURCE_DIR}/config/worlds")
  install(TARGETS me_mission_ros
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
  install(TARGETS mission_sim_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

if(CATKIN_ENABLE_TESTING AND TARGET mission_sim_node)
  add_rostest_gtest(test_mission_sim_ros test/mission/mission_sim.test
    test/mission/test_mission_sim_ros.cpp)
  me_use_ros(test_mission_sim_ros)
  add_dependencies(test_mission_sim_ros mission_sim_node)
endif()
