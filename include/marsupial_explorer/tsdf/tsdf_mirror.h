// Keeps a copy of a TSDF in step with a source through VoxelBlockArray updates (changed blocks or
// the full map), so planners on other nodes or robots hold the same map. Not thread-safe.
#pragma once

#include "marsupial_explorer/common/voxel_block_array.h"
#include "marsupial_explorer/tsdf/layer.h"

namespace me {

/// The changed blocks (or all, full_map) of a layer; clears the changed flags when asked.
VoxelBlockArray extractBlocks(Layer* layer, bool full_map, bool clear_changed);

class TsdfMirror {
 public:
  explicit TsdfMirror(const Layer::Config& config) : layer_(config) {}
  /// Applies an update; a full map replaces the layer (and its geometry). Throws MapIoError on a
  /// geometry mismatch or a malformed block, leaving the mirror unchanged.
  void apply(const VoxelBlockArray& update);
  const Layer& layer() const { return layer_; }
  std::size_t updatesApplied() const { return updates_; }

 private:
  Layer layer_;
  std::size_t updates_ = 0;
};

}  // namespace me
