// The planner's volumetric map M^V over a TSDF layer (paper §III-B, §III-C): frustum counts for
// Φ (eq. 5), T^s_avg of the occupied voxels under a footprint, capsule collision checks, and a
// revision counter per coarse region so the gain cache knows which frusta changed. Frustum counts
// and collision answers are memoised per exact query and dropped only when a block they depend on
// changes the state (unknown / free / occupied) of one of its voxels — the only thing those answers
// depend on — so a memoised answer always equals a fresh one. Const calls are thread-safe (the
// memo has a mutex) while neither the layer nor the revisions change.
#pragma once

#include "marsupial_explorer/planning/map_interfaces.h"
#include "marsupial_explorer/tsdf/layer.h"
#include "marsupial_explorer/tsdf/map_queries.h"

#include <array>
#include <cstdint>
#include <mutex>
#include <optional>
#include <unordered_map>
#include <vector>

namespace me {

class TsdfVolumetricMap : public VolumetricMap {
 public:
  struct Config {
    MapQueries::Config queries;
    FrustumConfig frustum;          //!< the sensor frustum of Φ (range, FOV, sub-sampling)
    double band_below_m = 1.0;      //!< semantic footprint: voxels from pose z − this …
    double band_above_m = 0.2;      //!< … up to pose z − this [m] (the floor under the body)
    double revision_cell_m = 4.0;   //!< edge of the regions whose changes are counted [m], > 0
    double surface_search_m = 3.0;  //!< surfaceHeight looks this far below its hint [m], > 0
    //! memoise frustum counts and collision answers (exact; false: every query walks the voxels,
    //! the benchmark's baseline)
    bool memoize = true;
    std::size_t max_memo_entries = 50000;  //!< each memo is cleared when it grows past this, > 0
    void validate() const;
  };

  /// What the memo did (cumulative).
  struct MemoStats {
    std::uint64_t frustum_hits = 0, frustum_misses = 0;
    std::uint64_t collision_hits = 0, collision_misses = 0;
    std::uint64_t collision_box_passes = 0;  //!< misses answered from the block states
    std::uint64_t blocks_marked = 0;         //!< blocks passed to markChanged
    std::uint64_t blocks_state_changed = 0;  //!< of those, blocks whose voxel states changed
    std::uint64_t frusta_invalidated = 0, collisions_invalidated = 0;
    //! invalidated frusta walked again whose counts came out the same (the price of ignoring
    //! occlusion and of block granularity)
    std::uint64_t frusta_recomputed_same = 0;
  };

  /// `layer` must outlive this object; call markChanged() after changing it.
  TsdfVolumetricMap(const Layer& layer, const Config& config);

  FrustumCounts frustumCounts(const Transform& T_W_S) const override;
  FootprintStats semanticFootprint(const PlanarPose& pose, double length_m,
                                   double width_m) const override;
  bool isFree(const Vec3d& p, double radius_m) const override;
  bool isSegmentFree(const Vec3d& a, const Vec3d& b, double radius_m) const override;
  /// The latest change tick among the regions the sphere's bounding box touches (or of the last
  /// whole-map change, if later).
  std::uint64_t revision(const Vec3d& center, double radius_m) const override;
  /// Walks the column down from z_hint for at most surface_search_m; the top face of the first
  /// occupied voxel below a free one.
  std::optional<double> surfaceHeight(double x, double y, double z_hint) const override;
  /// Walks the column up voxel by voxel from p (at most 20 m).
  std::optional<ColumnRun> columnAbove(const Vec3d& p, double z_top_m,
                                       double max_gap_m) const override;

  /// Records that these blocks changed (e.g. a VoxelBlockArray update was applied): advances
  /// their regions' revisions, and drops the memoised answers that depend on a block whose voxel
  /// states differ from the last time it was seen (an absent block is all unknown).
  void markChanged(const std::vector<Vec3i>& block_indices);
  /// Records that the whole layer changed (a full map, a load or a clear); refreshes the queries
  /// for a new voxel size.
  void markAllChanged();
  const MapQueries& queries() const { return *queries_; }
  MemoStats memoStats() const;

 private:
  /// 2 bits per voxel (the VoxelState), the voxels in linear order.
  using StateBits = std::vector<std::uint64_t>;
  struct FrustumEntry {
    FrustumCounts counts;
    Vec3d origin;
    Eigen::Matrix3d rotation;  //!< R_W_S
  };
  struct CollisionEntry {
    bool collision;
    Vec3i block_lo, block_hi;  //!< the blocks whose voxels the check may read
  };
  /// The exact query (the bits of its doubles) as a hashable key.
  struct Key {
    std::array<double, 12> values{};
    bool operator==(const Key& o) const;  //!< bitwise
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const noexcept;
  };

  Vec3i regionOf(const Vec3d& p) const;
  StateBits stateBits(const Vec3i& block) const;
  void snapshotStates();
  float occupiedDistance() const;  //!< MapQueries' occupied threshold [m]
  /// Refreshes the stored states of one block; true when they changed.
  bool updateStates(const Vec3i& block);
  /// False only when no sample of the frustum can fall into the block (range and field of view,
  /// occlusion ignored).
  bool frustumMayTouch(const FrustumEntry& e, const Vec3i& block) const;
  bool edgeInCollision(const Vec3d& a, const Vec3d& b, double radius_m) const;
  /// True when every voxel of the box [g_lo, g_hi] is free (or unknown, when unknown space is
  /// not an obstacle), read from the block states: an edge whose voxel box passes needs no walk.
  bool boxPassable(const Vec3i& g_lo, const Vec3i& g_hi) const;
  void dropDependents(const std::vector<Vec3i>& changed_blocks);

  const Layer& layer_;
  Config config_;
  std::optional<MapQueries> queries_;  //!< re-made when the layer's geometry may have changed
  std::vector<Vec3d> directions_S_;
  std::unordered_map<Vec3i, std::uint64_t, Vec3iHash> region_revisions_;
  std::uint64_t tick_ = 0;   //!< advanced by every change
  std::uint64_t epoch_ = 0;  //!< tick of the last whole-map change
  std::unordered_map<Vec3i, StateBits, Vec3iHash> block_states_;  //!< as last seen (memo only)
  mutable std::mutex memo_mutex_;
  mutable std::unordered_map<Key, FrustumEntry, KeyHash> frustum_memo_;
  mutable std::unordered_map<Key, CollisionEntry, KeyHash> collision_memo_;
  //! counts of the frusta the last markChanged invalidated (for frusta_recomputed_same)
  mutable std::unordered_map<Key, FrustumCounts, KeyHash> invalidated_frusta_;
  mutable MemoStats stats_;
};

}  // namespace me
