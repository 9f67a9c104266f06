// The free space of a World on a coarse voxel grid, with each free voxel's floor classified
// against the ground robot's ground-truth reachability: on the ground robot's side, or beyond the
// barrier (a place that needs a flyer), and which connected region beyond the barrier it is in.
// Immutable after construction; const methods are thread-safe.
#pragma once

#include "marsupial_explorer/sim/reachability.h"
#include "marsupial_explorer/sim/world.h"

#include <cstdint>
#include <vector>

namespace me {

class FreeSpaceGrid {
 public:
  struct Config {
    double voxel_size_m = 0.25;  //!< voxel edge [m], > 0
    //! A free voxel is beyond the barrier when its floor lies at least this far (breadth-first
    //! through free space the aerial robot fits) from every ground-reachable floor [m]; the same
    //! rule as Reachability's deployment boundary.
    double deployment_depth_m = 1.0;
    double aerial_clearance_m = 0.6;  //!< vertical overlap that connects neighbouring columns [m]
    //! Smaller connected regions (the top of a boulder, a hall's corners) stay ground-side [m³].
    double min_region_m3 = 2.0;
    void validate() const;
  };

  /// Samples every column of the world's bounds (World::groundLevels) and classifies its floors
  /// against `reach` (computed for the ground robot from its start).
  FreeSpaceGrid(const World& world, const ReachabilityMap& reach, const Config& config);

  const Config& config() const { return config_; }
  const Vec3d& origin() const { return origin_; }  //!< corner of voxel (0, 0, 0) [m]
  const Vec3i& dims() const { return dims_; }
  double voxelVolume() const { return vol_; }

  /// Flat index of voxel (ix, iy, iz), or -1 outside the grid.
  std::int64_t index(const Vec3i& v) const;
  std::int64_t indexOf(const Vec3d& p_W) const;
  Vec3i voxelOf(const Vec3d& p_W) const;
  Vec3d center(std::int64_t index) const;
  std::size_t size() const { return flags_.size(); }

  bool isFree(std::int64_t i) const { return i >= 0 && (flags_[i] & kFree); }
  bool isBeyondBarrier(std::int64_t i) const { return i >= 0 && (flags_[i] & kBeyond); }
  /// Region beyond the barrier the voxel belongs to (0, 1, …), -1 for ground-side or not free.
  int region(std::int64_t i) const { return i >= 0 ? region_[i] : -1; }

  /// The points of `boundary_W` (Reachability's deployment boundary) that lead to a region beyond
  /// the barrier: a beyond voxel lies within deployment_depth_m + 2 voxels of them, or the
  /// shortest way from the reachable floors to a region beyond starts that near them (a shaft's
  /// boundary on the floor, metres below the loft it leads to; world_truth.cpp's rule).
  std::vector<Vec3d> barrierPoints(const std::vector<Vec3d>& boundary_W) const;
  /// The region beyond whose shortest way in from the reachable floors starts nearest p_W, within
  /// radius_m, or -1 (a shaft's loft, entered from the floor under the shaft).
  int regionEnteredNear(const Vec3d& p_W, double radius_m) const;

  std::size_t freeCount() const { return free_count_; }
  std::size_t beyondCount() const { return beyond_count_; }
  std::size_t regionCount() const { return region_voxels_.size(); }
  std::size_t regionVoxels(int region) const { return region_voxels_.at(region); }
  double freeVolumeM3() const { return free_count_ * vol_; }
  double beyondVolumeM3() const { return beyond_count_ * vol_; }

 private:
  static constexpr std::uint8_t kFree = 1, kBeyond = 2;
  struct Runs;
  Runs columnRuns(const World& world, const ReachabilityMap& reach) const;
  void flyerSteps(const Runs& runs, std::vector<int>* steps,
                  std::vector<std::uint32_t>* root) const;
  /// The connected regions of the runs beyond the barrier (per run, its region or -1); counts
  /// the regions in region_voxels_.
  std::vector<std::int32_t> beyondRegions(const Runs& runs,
                                          const std::vector<std::uint8_t>& beyond);
  void classifyVoxels(const Runs& runs, const std::vector<std::uint8_t>& beyond,
                      const std::vector<std::int32_t>& run_region);
  /// Returns the old region ids' new ones (-1: dropped).
  std::vector<std::int32_t> dropSmallRegions();
  Config config_;
  Vec3d origin_ = Vec3d::Zero();
  Vec3i dims_ = Vec3i::Zero();
  double vol_ = 0.0;
  std::vector<std::uint8_t> flags_;
  std::vector<std::int32_t> region_;
  std::vector<std::size_t> region_voxels_;
  //! the reachable floors (column centre, floor height) where the shortest ways to the kept
  //! regions beyond start
  std::vector<Vec3d> beyond_roots_W_;
  struct WayIn {
    Vec3d root_W;  //!< the floor (column centre, floor height) the way starts from
    int region;    //!< the kept region it leads to
  };
  std::vector<WayIn> ways_in_;
  std::size_t free_count_ = 0, beyond_count_ = 0;
};

}  // namespace me
