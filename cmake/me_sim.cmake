# me_sim: synthetic subterranean worlds, ground truth, LiDAR / RGB-D / robot models. No ROS.
add_library(me_sim
  src/sim/ground_truth.cpp
  src/sim/lidar_model.cpp
  src/sim/material.cpp
  src/sim/point_cloud_fields.cpp
  src/sim/primitive.cpp
  src/sim/ray_fan.cpp
  src/sim/reachability.cpp
  src/sim/rgbd_model.cpp
  src/sim/robot_model.cpp
  src/sim/top_down_render.cpp
  src/sim/world.cpp
  src/sim/world_barriers.cpp
  src/sim/world_builder.cpp
  src/sim/world_features.cpp
  src/sim/world_generator.cpp
  src/sim/world_layout.cpp
  src/sim/world_spec.cpp
  src/sim/world_truth.cpp
  src/sim/world_yaml.cpp)
target_link_libraries(me_sim PUBLIC me_common PRIVATE yaml-cpp)
# The ray caster's inner loop calls across files: let the compiler inline them (LTO) and call
# within the library directly rather than through the PLT.
target_compile_options(me_sim PRIVATE -fno-semantic-interposition)
include(CheckIPOSupported)
check_ipo_supported(RESULT me_sim_ipo OUTPUT me_sim_ipo_msg LANGUAGES CXX)
if(me_sim_ipo)
  set_property(TARGET me_sim PROPERTY INTERPROCEDURAL_OPTIMIZATION TRUE)
endif()

install(TARGETS me_sim
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

me_add_gtest(test_sim
  test/sim/test_ground_truth.cpp
  test/sim/test_ray_fan.cpp
  test/sim/test_sensors.cpp
  test/sim/test_world.cpp
  LIBS me_sim)

add_executable(world_render src/tools/world_render.cpp)
target_link_libraries(world_render me_sim ${OpenCV_LIBS} Boost::program_options)
target_compile_definitions(world_render PRIVATE ME_WORLDS_DIR="${PROJECT_SOURCE_DIR}/config/worlds")

# Procedural worlds: a few seeds of every family against their ground truth.
me_add_gtest(test_world_generator test/sim/test_world_generator.cpp LIBS me_sim)

add_executable(world_gen src/tools/world_gen.cpp)
target_link_libraries(world_gen me_sim Boost::program_options)
# world_gen's arguments and files, and scripts/world_bench's arguments and table (no missions).
me_add_gtest(test_world_gen_tools test/sim/test_world_gen_tools.cpp LIBS me_common)
if(TARGET test_world_gen_tools)
  add_dependencies(test_world_gen_tools world_gen)
  target_compile_definitions(test_world_gen_tools PRIVATE ME_WORLD_GEN="$<TARGET_FILE:world_gen>")
endif()

me_add_benchmark(bench_sim bench/bench_sim.cpp LIBS me_sim)
if(TARGET bench_sim)
  target_compile_definitions(bench_sim PRIVATE ME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# ROS side: message conversions and the bag writer behind make_bag.
add_library(me_sim_ros
  src/ros/sim_bag_writer.cpp
  src/ros/sim_conversions.cpp)
target_link_libraries(me_sim_ros me_ros me_sim)
me_use_ros(me_sim_ros)

add_executable(make_bag src/tools/make_bag.cpp)
target_link_libraries(make_bag me_sim_ros Boost::program_options)
target_compile_definitions(make_bag PRIVATE ME_WORLDS_DIR="${PROJECT_SOURCE_DIR}/config/worlds")
me_use_ros(make_bag)
install(TARGETS make_bag me_sim_ros world_gen world_render
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

me_add_gtest(test_sim_ros test/sim/test_sim_ros.cpp LIBS me_sim_ros)
if(TARGET test_sim_ros)
  me_use_ros(test_sim_ros)
  add_dependencies(test_sim_ros make_bag)
  target_compile_definitions(test_sim_ros PRIVATE ME_MAKE_BAG="$<TARGET_FILE:make_bag>")
endif()

if(CATKIN_ENABLE_TESTING)
  add_rostest_gtest(test_sim_bag_replay_ros test/rostest/sim_bag_replay.test
    test/rostest/test_sim_bag_replay.cpp)
  target_link_libraries(test_sim_bag_replay_ros me_sim_ros)
  me_use_ros(test_sim_bag_replay_ros)
  add_dependencies(test_sim_bag_replay_ros make_bag)
  target_compile_definitions(test_sim_bag_replay_ros PRIVATE
    ME_MAKE_BAG="$<TARGET_FILE:make_bag>" ME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
