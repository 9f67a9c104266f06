// Keeps a copy of a TSDF in step with a source through VoxelBlockArray updates (changed blocks or
// the full map), so planners on other nodes or robots hold the same map. The geometry (voxel size,
// block size) comes from the Config, not from the first message; values outside their domain are
// dropped and counted. Not thread-safe.
#pragma once

#include "marsupial_explorer/common/voxel_block_array.h"
#include "marsupial_explorer/tsdf/layer.h"

#include <cstdint>
#include <vector>

namespace me {

/// The changed blocks (or all, full_map) of a layer; clears the changed flags when asked.
VoxelBlockArray extractBlocks(Layer* layer, bool full_map, bool clear_changed);

class TsdfMirror {
 public:
  struct Config {
    Layer::Config layer;  //!< the geometry the source must send (voxel size [m], N)
    //! a full map of another voxel size or block size replaces the geometry (false: such a map is
    //! refused, so one foreign message cannot re-configure the mirror)
    bool accept_geometry_change = false;
    void validate() const { layer.validate(); }
  };
  /// What apply() refused or dropped (cumulative).
  struct Stats {
    std::uint64_t geometry_changes_refused = 0;  //!< full maps of another geometry
    std::uint64_t blocks_dropped = 0;            //!< index beyond the 32-bit voxel index range
    //! voxels with a non-finite distance or a negative / non-finite weight (made unobserved)
    std::uint64_t voxels_dropped = 0;
    //! voxels whose T^s lies outside [0, 1] (NaN = none is valid) or whose T^s weight is negative /
    //! non-finite (T^s cleared, the distance kept)
    std::uint64_t traversability_dropped = 0;
  };

  explicit TsdfMirror(const Config& config);
  /// Applies an update; a full map replaces the layer. Throws MapIoError (and changes nothing) on
  /// a geometry mismatch (for a full map unless accept_geometry_change) or a malformed block;
  /// drops and counts out-of-range blocks and out-of-domain voxel values. Returns the indices of
  /// the blocks it wrote.
  std::vector<Vec3i> apply(const VoxelBlockArray& update);
  const Layer& layer() const { return layer_; }
  std::size_t updatesApplied() const { return updates_; }
  const Stats& stats() const { return stats_; }

  /// Largest |block index| per axis whose voxels all have a 32-bit global index
  /// (Layer::maxBlockIndex).
  static std::int64_t maxBlockIndex(int voxels_per_side) {
    return Layer::maxBlockIndex(voxels_per_side);
  }

 private:
  /// The layer config the update asks for; throws when it may not have it.
  Layer::Config geometryOf(const VoxelBlockArray& update);

  Config config_;
  Layer layer_;
  std::size_t updates_ = 0;
  Stats stats_;
};

}  // namespace me
