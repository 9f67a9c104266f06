// Read-only queries on a TSDF Layer for the planners (paper §III-B, §III-C): state and distance at
// a point, T^s_avg under a footprint (paper eq. for V_P^occ), frustum counts for the volumetric
// gain, capsule collision checks along graph edges. Thread-safe for concurrent readers of an
// unchanging layer (each call keeps its own block cache).
#pragma once

#include "marsupial_explorer/common/frustum_counts.h"
#include "marsupial_explorer/common/polygon_raster.h"
#include "marsupial_explorer/common/traversability_grid.h"
#include "marsupial_explorer/tsdf/layer.h"

#include <vector>

namespace me {

/// A sensor frustum sampled by rays: x forward, y left, z up in the sensor frame.
struct FrustumConfig {
  double horizontal_fov_rad = 1.5708;  //!< full horizontal field of view [rad], (0, 2pi]
  double vertical_fov_rad = 1.0472;    //!< full vertical field of view [rad], (0, pi)
  double max_range_m = 10.0;           //!< [m], > 0
  double subsample_m = 0.4;  //!< sample spacing along rays and between rays at max range [m]
  void validate() const;
};

class MapQueries {
 public:
  struct Config {
    StateConfig state;
    bool unknown_is_occupied = true;  //!< collision checks treat unknown voxels as obstacles
    void validate() const;
  };
  MapQueries(const Layer& layer, const Config& config);

  VoxelState state(const Vec3d& p_W) const;
  VoxelState state(const TsdfVoxel* v) const {
    return v ? voxelState(*v, occupied_distance_m_, config_.state.min_weight)
             : VoxelState::kUnknown;
  }
  /// Fused distance [m] at p; NaN when unknown.
  float distance(const Vec3d& p_W) const;

  /// T^s_avg over the occupied voxels with T^s whose centres project into the convex polygon (world
  /// xy) and lie in [z_min, z_max] (paper V_P^occ). unknown_fraction: polygon columns with no
  /// occupied voxel in the band; cell_count: columns. Throws std::invalid_argument on a bad
  /// polygon.
  FootprintStats footprint(const Polygon2d& polygon_W, double z_min_m, double z_max_m) const;

  /// Counts samples p = o + k·s·d_ij (k = 1..range/s) of the frustum at T_W_S by state; a ray stops
  /// after its first occupied sample (occlusion).
  FrustumCounts frustum(const Transform& T_W_S, const FrustumConfig& frustum) const;
  /// The sample ray directions in the sensor frame for a frustum configuration.
  static std::vector<Vec3d> frustumDirections(const FrustumConfig& frustum);
  FrustumCounts frustum(const Transform& T_W_S, const FrustumConfig& frustum,
                        const std::vector<Vec3d>& directions_S) const;

  /// True when a voxel whose centre lies within radius of segment ab is occupied (or unknown, when
  /// unknown_is_occupied).
  bool edgeInCollision(const Vec3d& a_W, const Vec3d& b_W, double radius_m) const;

  const Layer& layer() const { return layer_; }

 private:
  const Layer& layer_;
  Config config_;
  float occupied_distance_m_;
};

}  // namespace me
