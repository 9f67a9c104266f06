# me_planning: the hierarchical graph planner's core (paper §III-C). No ROS.
add_library(me_planning
  src/planning/confidence.cpp
  src/planning/deployment_detector.cpp
  src/planning/dtw.cpp
  src/planning/gain_evaluator.cpp
  src/planning/global_graph.cpp
  src/planning/graph_search.cpp
  src/planning/hierarchical_planner.cpp
  src/planning/indexed_graph.cpp
  src/planning/local_graph.cpp
  src/planning/path_clustering.cpp
  src/planning/point_index.cpp
  src/planning/unified_graph.cpp
  src/planning/volumetric_gain.cpp)
target_link_libraries(me_planning PUBLIC me_common)

me_add_gtest(test_planning
  test/planning/test_graph_search.cpp
  test/planning/test_dtw_clustering.cpp
  test/planning/test_confidence_gain.cpp
  test/planning/test_deployment_detector.cpp
  test/planning/test_hierarchical_planner.cpp
  test/planning/test_global_graph.cpp
  LIBS me_planning)

install(TARGETS me_planning
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
