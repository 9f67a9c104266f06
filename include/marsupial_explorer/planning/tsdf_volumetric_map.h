// The planner's volumetric map M^V over a TSDF layer (paper §III-B, §III-C): frustum counts for
// Φ (eq. 6), T^s_avg of the occupied voxels under a footprint, capsule collision checks, and a
// revision counter per coarse region so the gain cache knows which frusta changed. Const calls
// are thread-safe while neither the layer nor the revisions change.
#pragma once

#include "marsupial_explorer/planning/map_interfaces.h"
#include "marsupial_explorer/tsdf/layer.h"
#include "marsupial_explorer/tsdf/map_queries.h"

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
    void validate() const;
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

  /// Records that these blocks changed (e.g. a VoxelBlockArray update was applied).
  void markChanged(const std::vector<Vec3i>& block_indices);
  /// Records that the whole layer changed (a full map, a load or a clear); refreshes the queries
  /// for a new voxel size.
  void markAllChanged();
  const MapQueries& queries() const { return *queries_; }

 private:
  Vec3i regionOf(const Vec3d& p) const;

  const Layer& layer_;
  Config config_;
  std::optional<MapQueries> queries_;  //!< re-made when the layer's geometry may have changed
  std::vector<Vec3d> directions_S_;
  std::unordered_map<Vec3i, std::uint64_t, Vec3iHash> region_revisions_;
  std::uint64_t tick_ = 0;   //!< advanced by every change
  std::uint64_t epoch_ = 0;  //!< tick of the last whole-map change
};

}  // namespace me
