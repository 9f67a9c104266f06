# libFuzzer harnesses (docs/fuzzing.md), built by scripts/fuzz with clang outside catkin's gcc
# build: cmake -S test/fuzz -B .ws/fuzz -DCMAKE_CXX_COMPILER=clang++. The core sources each
# harness needs are compiled again here with ASan + UBSan and libFuzzer's coverage hooks; the
# ROS message types used by the cloud and image decoders are header-only.
cmake_minimum_required(VERSION 3.16)
project(marsupial_explorer_fuzz CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "libFuzzer needs clang: -DCMAKE_CXX_COMPILER=clang++")
endif()
get_filename_component(ME_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)

find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(octomap REQUIRED)
find_path(PCL_LZF_DIR pcl/io/lzf.h PATH_SUFFIXES pcl-1.13 pcl-1.12 pcl-1.11 REQUIRED)
find_library(PCL_IO_LIBRARY NAMES pcl_io REQUIRED)
find_library(PCL_COMMON_LIBRARY NAMES pcl_common REQUIRED)

# Sanitizers abort on the first error (UBSan included), so every finding is a crash libFuzzer
# reports and saves.
set(ME_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_compile_options(-O1 -g ${ME_SANITIZE} -fsanitize=fuzzer-no-link -Wall -Wno-unused-parameter)
add_link_options(${ME_SANITIZE})

# Everything the harnesses reach, as one static library: each harness links only what it uses.
add_library(me_fuzz_core STATIC
  ${ME_ROOT}/src/common/atomic_file.cpp
  ${ME_ROOT}/src/common/cloud_file.cpp
  ${ME_ROOT}/src/common/colormap.cpp
  ${ME_ROOT}/src/common/config_check.cpp
  ${ME_ROOT}/src/common/file_read.cpp
  ${ME_ROOT}/src/common/navigation_graph.cpp
  ${ME_ROOT}/src/common/pcd_file.cpp
  ${ME_ROOT}/src/common/ply_file.cpp
  ${ME_ROOT}/src/common/polygon_raster.cpp
  ${ME_ROOT}/src/common/terrain_class.cpp
  ${ME_ROOT}/src/common/transform.cpp
  ${ME_ROOT}/src/common/traversability_grid.cpp
  ${ME_ROOT}/src/elevation/elevation_map.cpp
  ${ME_ROOT}/src/elevation/elevation_map_io.cpp
  ${ME_ROOT}/src/elevation/terrain_risk.cpp
  ${ME_ROOT}/src/ros/cloud_decode.cpp
  ${ME_ROOT}/src/ros/semantic_conversions.cpp
  ${ME_ROOT}/src/semantics/camera_model.cpp
  ${ME_ROOT}/src/semantics/label_image_segmenter.cpp
  ${ME_ROOT}/src/semantics/normal_estimator.cpp
  ${ME_ROOT}/src/semantics/semantic_fusion.cpp
  ${ME_ROOT}/src/semantics/semantic_projector.cpp
  ${ME_ROOT}/src/semantics/traversability_decay.cpp
  ${ME_ROOT}/src/sim/ground_truth.cpp
  ${ME_ROOT}/src/sim/material.cpp
  ${ME_ROOT}/src/sim/primitive.cpp
  ${ME_ROOT}/src/sim/world.cpp
  ${ME_ROOT}/src/sim/world_barriers.cpp
  ${ME_ROOT}/src/sim/world_builder.cpp
  ${ME_ROOT}/src/sim/world_features.cpp
  ${ME_ROOT}/src/sim/world_layout.cpp
  ${ME_ROOT}/src/sim/world_spec.cpp
  ${ME_ROOT}/src/sim/world_truth.cpp
  ${ME_ROOT}/src/sim/world_yaml.cpp
  ${ME_ROOT}/src/tsdf/layer.cpp
  ${ME_ROOT}/src/tsdf/map_io.cpp)
target_include_directories(me_fuzz_core PUBLIC ${ME_ROOT}/include)
target_include_directories(me_fuzz_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS}
  ${OCTOMAP_INCLUDE_DIRS} ${PCL_LZF_DIR})
target_link_libraries(me_fuzz_core PUBLIC Eigen3::Eigen yaml-cpp ${OpenCV_LIBS}
  ${OCTOMAP_LIBRARIES} ${PCL_IO_LIBRARY} ${PCL_COMMON_LIBRARY})

# One executable per harness: fuzz_<name> from <name>.cpp; its seed corpus is <name>/.
set(ME_FUZZ_HARNESSES cloud_decode pcd ply kitti_bin tsdf_map elevation_map world image)
foreach(h ${ME_FUZZ_HARNESSES})
  add_executable(fuzz_${h} ${CMAKE_CURRENT_SOURCE_DIR}/${h}.cpp)
  target_link_libraries(fuzz_${h} me_fuzz_core)
  target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
endforeach()
