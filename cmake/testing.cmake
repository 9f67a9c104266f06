# Helpers for tests and benchmarks.
#   me_add_gtest(<name> <sources...> LIBS <targets...>)   a gtest that needs no roscore
#   me_add_benchmark(<name> <sources...> LIBS <targets...>)  Google Benchmark program in bench/
find_package(benchmark QUIET)
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
endif()

function(me_add_gtest name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  if(CATKIN_ENABLE_TESTING)
    catkin_add_gtest(${name} ${ARG_UNPARSED_ARGUMENTS}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} ${ARG_LIBS} gtest_main)
    target_compile_definitions(${name} PRIVATE
      ME_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      ME_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data/real")
  endif()
endfunction()

function(me_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  if(benchmark_FOUND)
    add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
    target_link_libraries(${name} ${ARG_LIBS} benchmark::benchmark)
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  endif()
endfunction()
