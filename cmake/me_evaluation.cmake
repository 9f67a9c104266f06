# me_evaluation: mission evaluation against a sim World's ground truth (coverage, deployment vs the
# true barrier, handoff bytes, CPU, real-time factor) and the report (report.md, metrics.json,
# PNGs). No ROS; OpenCV for the pictures.
add_library(me_evaluation
  src/evaluation/coverage_tracker.cpp
  src/evaluation/free_space_grid.cpp
  src/evaluation/mission_metrics.cpp
  src/evaluation/report_writer.cpp)
target_link_libraries(me_evaluation PUBLIC me_sim PRIVATE ${OpenCV_LIBS} nlohmann_json::nlohmann_json)

me_add_gtest(test_evaluation
  test/evaluation/test_coverage_tracker.cpp
  test/evaluation/test_mission_metrics.cpp
  test/evaluation/test_report_writer.cpp
  LIBS me_evaluation yaml-cpp ${OpenCV_LIBS})

# scripts/demo's argument handling and scripts/mission_seeds' table (no ROS, no build needed).
me_add_gtest(test_demo_scripts test/evaluation/test_demo_scripts.cpp LIBS me_common)

install(TARGETS me_evaluation
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

# ROS side: the mission_evaluator node and the offline replay_eval tool share MissionEvaluation
# (messages → the core). topic_tools: ShapeShifter reads handoff_log of either message type.
if(TARGET me_ros)
  add_library(me_evaluation_ros src/ros/mission_evaluation.cpp src/ros/mission_evaluator_node.cpp
    src/ros/node_cpu.cpp)
  target_link_libraries(me_evaluation_ros me_ros me_evaluation topic_tools)
  me_use_ros(me_evaluation_ros)
  target_compile_definitions(me_evaluation_ros PRIVATE
    ME_WORLDS_DIR="${PROJECT_SOURCE_DIR}/config/worlds")
  add_executable(mission_evaluator_node src/nodes/mission_evaluator_node.cpp)
  target_link_libraries(mission_evaluator_node me_evaluation_ros)
  me_use_ros(mission_evaluator_node)
  add_executable(replay_eval src/tools/replay_eval.cpp)
  target_link_libraries(replay_eval me_evaluation_ros Boost::program_options)
  me_use_ros(replay_eval)
  target_compile_definitions(replay_eval PRIVATE ME_WORLDS_DIR="${PROJECT_SOURCE_DIR}/config/worlds")
  install(TARGETS me_evaluation_ros
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
  install(TARGETS mission_evaluator_node replay_eval
    RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

  me_add_gtest(test_replay_eval test/evaluation/test_replay_eval.cpp LIBS me_common yaml-cpp)
  if(TARGET test_replay_eval AND TARGET make_bag)
    me_use_ros(test_replay_eval)
    add_dependencies(test_replay_eval replay_eval make_bag)
    target_compile_definitions(test_replay_eval PRIVATE
      ME_REPLAY_EVAL="$<TARGET_FILE:replay_eval>" ME_MAKE_BAG="$<TARGET_FILE:make_bag>")
  endif()
endif()

if(CATKIN_ENABLE_TESTING AND TARGET me_evaluation_ros)
  add_rostest_gtest(test_mission_evaluator_ros test/evaluation/mission_evaluator.test
    test/evaluation/test_mission_evaluator_node.cpp)
  target_link_libraries(test_mission_evaluator_ros yaml-cpp)
  me_use_ros(test_mission_evaluator_ros)
  add_dependencies(test_mission_evaluator_ros mission_evaluator_node)
endif()

# The short closed-loop mission on stairs_short (here because
# evaluation is the last module): sim_mission.launch with every node, the
# evaluator's metrics.json checked by a Python test node (~150 simulated seconds).
if(CATKIN_ENABLE_TESTING AND TARGET mission_sim_node AND TARGET mission_evaluator_node AND
   TARGET graph_planner_node)
  add_rostest(test/mission/short_mission.test)
  add_rostest(test/mission/drop_mission.test)
  add_rostest(test/mission/gen_drop_mission.test)
  add_rostest(test/mission/gen_open_mission.test)
endif()
