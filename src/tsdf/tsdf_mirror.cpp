#include "marsupial_explorer/tsdf/tsdf_mirror.h"

#include "marsupial_explorer/tsdf/map_io.h"

#include <cmath>

namespace me {

VoxelBlockArray extractBlocks(Layer* layer, bool full_map, bool clear_changed) {
  VoxelBlockArray out;
  out.voxel_size_m = static_cast<float>(layer->voxelSize());
  out.voxels_per_side = static_cast<std::uint32_t>(layer->voxelsPerSide());
  out.full_map = full_map;
  for (const Vec3i& i : layer->sortedBlockIndices()) {
    Block* b = layer->block(i);
    if (full_map || b->changed()) out.blocks.push_back(VoxelBlockData{i, packBlock(*b)});
    if (clear_changed) b->setChanged(false);
  }
  return out;
}

void TsdfMirror::apply(const VoxelBlockArray& update) {
  Layer::Config config = layer_.config();
  if (update.full_map) {
    // Keep the exact double when the float on the wire is the same size.
    if (static_cast<float>(config.voxel_size_m) != update.voxel_size_m) {
      config.voxel_size_m = update.voxel_size_m;
    }
    config.voxels_per_side = static_cast<int>(update.voxels_per_side);
    try {
      config.validate();
    } catch (const std::exception& e) {
      throw MapIoError(std::string("VoxelBlockArray: ") + e.what());
    }
  } else if (std::fabs(update.voxel_size_m - static_cast<float>(config.voxel_size_m)) > 1e-6f ||
             static_cast<int>(update.voxels_per_side) != config.voxels_per_side) {
    throw MapIoError("VoxelBlockArray: voxel size " + std::to_string(update.voxel_size_m) + " / " +
                     std::to_string(update.voxels_per_side) + " per side does not match the map (" +
                     std::to_string(config.voxel_size_m) + " / " +
                     std::to_string(config.voxels_per_side) + ")");
  }
  // Decode everything first, so a malformed block leaves the mirror unchanged.
  Layer staged(config);
  for (const VoxelBlockData& d : update.blocks) unpackBlock(d.data, &staged.allocateBlock(d.index));
  if (update.full_map) {
    layer_ = std::move(staged);
  } else {
    for (const VoxelBlockData& d : update.blocks) {
      layer_.allocateBlock(d.index) = *staged.block(d.index);
    }
  }
  ++updates_;
}

}  // namespace me
