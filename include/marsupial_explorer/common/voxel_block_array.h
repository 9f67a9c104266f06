// Core twin of VoxelBlockArray.msg: TSDF blocks in transit (index + packed voxel bytes).
#pragma once

#include "marsupial_explorer/common/types.h"

#include <cstdint>
#include <vector>

namespace me {

struct VoxelBlockData {
  Vec3i index =
      Vec3i::Zero();  //!< block index (block origin = index · voxels_per_side · voxel size)
  std::vector<std::uint8_t> data;  //!< packed voxels, format owned by the TSDF module
};

struct VoxelBlockArray {
  Header header;
  float voxel_size_m = 0.1f;
  std::uint32_t voxels_per_side = 8;
  std::vector<VoxelBlockData> blocks;
  bool full_map = false;  //!< the receiver replaces its map with these blocks
};

}  // namespace me
