// What the planner asks of the maps (paper §III-C): the 2.5D terrain map M^G for ground height and
// T^g under a footprint, and the 3D map M^V (the TSDF) for frustum counts, T^s under a footprint
// and collision checks. Implementations must allow concurrent const calls.
#pragma once

#include "marsupial_explorer/common/traversability_grid.h"
#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/planning/volumetric_gain.h"

#include <cstdint>
#include <optional>

namespace me {

/// A pose on the terrain: position and heading (the paper's ζ = (x, y, z, ψ)).
struct PlanarPose {
  Vec3d position = Vec3d::Zero();
  double yaw = 0.0;
};

/// The floor-level body check of a ground edge (TerrainMap::floorObstructed): the footprint
/// swept along the edge must not brush terrain that rises above the floor under the edge.
struct FloorClearance {
  double radius_m = 0.55;    //!< half width of the swept footprint at the floor [m], >= 0
  double max_rise_m = 0.25;  //!< terrain higher than this above the edge's floor is in the way [m]
  //! a part of the edge whose own floor has T^g below this is a barrier the path's confidence
  //! judges (stairs, a rock it drives over); the terrain beside that part is not counted
  double min_trav = 0.5;
};

class TerrainMap {
 public:
  virtual ~TerrainMap() = default;
  /// Height [m] of the terrain surface at (x, y) nearest below-or-at `z_hint` + a step (multi-level
  /// aware); nullopt where unknown.
  virtual std::optional<double> groundHeight(double x, double y, double z_hint) const = 0;
  /// Whether (x, y) lies within the map's extent, observed or not (a robot-centric map covers a
  /// window around the robot; outside it nothing is known). Default: everywhere.
  virtual bool covers(double /*x*/, double /*y*/) const { return true; }
  /// T^g statistics of the cells under the footprint rectangle (paper §III-A).
  virtual FootprintStats geometricFootprint(const PlanarPose& pose, double length_m,
                                            double width_m) const = 0;
  /// Whether known terrain within `c.radius_m` of the segment a–b (points on the floor, its
  /// ground projection) rises more than `c.max_rise_m` above the floor under the segment's
  /// nearest point (where the map knows that floor): a rock or a wall the body would brush below
  /// the collision capsule. `leaving_a`: terrain within the
  /// radius of a that the segment does not come closer to is not counted (a robot standing by a
  /// rock may drive away from it). A map that cannot tell returns false (the default).
  virtual bool floorObstructed(const Vec3d& /*a*/, const Vec3d& /*b*/, const FloorClearance& /*c*/,
                               bool /*leaving_a*/) const {
    return false;
  }
};

/// The observed air of a map column above a point (VolumetricMap::columnAbove).
struct ColumnRun {
  double free_top_m = 0.0;  //!< top of the observed free run that starts at the query point [m]
  //! bottom of the observed occupied surface that ends the run (a ceiling seen from below), or
  //! nullopt: the run ends in unobserved space or at the query's top
  std::optional<double> ceiling_m;
};

class VolumetricMap {
 public:
  virtual ~VolumetricMap() = default;
  /// Unknown / free / occupied voxel counts in the sensor frustum of a sensor at `T_W_S`.
  virtual FrustumCounts frustumCounts(const Transform& T_W_S) const = 0;
  /// T^s_avg of occupied voxels whose centres project into the footprint, within a band below
  /// the pose's z (paper's V_P^occ).
  virtual FootprintStats semanticFootprint(const PlanarPose& pose, double length_m,
                                           double width_m) const = 0;
  /// True when a sphere of `radius_m` at `p` is clear of occupied (and, if the map says so,
  /// unknown) space.
  virtual bool isFree(const Vec3d& p, double radius_m) const = 0;
  /// True when the capsule of `radius_m` around segment a–b is clear.
  virtual bool isSegmentFree(const Vec3d& a, const Vec3d& b, double radius_m) const = 0;
  /// A number that changes whenever any voxel within `radius_m` of `center` changes; lets the
  /// planner reuse gains whose frustum did not change. A map without such tracking returns a new
  /// value on every call (no caching).
  virtual std::uint64_t revision(const Vec3d& center, double radius_m) const = 0;
  /// Height [m] of the top of the first occupied surface at or below `z_hint` in the column at
  /// (x, y) that has observed free space above it; the ground planner's fall-back where the
  /// terrain map has no cell. nullopt where the map cannot tell (the default).
  virtual std::optional<double> surfaceHeight(double /*x*/, double /*y*/, double /*z_hint*/) const {
    return std::nullopt;
  }
  /// The observed free run of the column at (p.x, p.y) from p.z up to at most z_top_m, with
  /// unobserved gaps of at most max_gap_m inside it; nullopt where p itself is not observed free or
  /// the map cannot tell (the default).
  virtual std::optional<ColumnRun> columnAbove(const Vec3d& /*p*/, double /*z_top_m*/,
                                               double /*max_gap_m*/) const {
    return std::nullopt;
  }
};

}  // namespace me
