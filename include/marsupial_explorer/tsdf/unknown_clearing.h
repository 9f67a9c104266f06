// Marks the never-observed voxels of a region around the robot as free, like voxblox's "clear
// sphere for planning": the space the robot's body stands in holds no rock, but a LiDAR with a
// 45° vertical field of view never sees the ground and the air within ~1.7 m of a Husky, so a
// robot that has not moved yet would find its own surroundings unknown and its planner could
// connect nothing to it. Observed voxels (weight ≥ min_weight) are never changed, so whatever a
// scan has seen — a rock in front of the robot — stays as seen. The region is a vertical cylinder
// above the robot's base frame. No ROS.
#pragma once

#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/tsdf/layer.h"

#include <cstddef>

namespace me {

struct UnknownClearingConfig {
  double radius_m = 0.0;  //!< horizontal radius around the base frame's origin [m]; 0 = off, ≥ 0
  double z_min_m = 0.1;   //!< the cylinder's bottom above the base frame's origin [m]
  double z_max_m = 1.0;   //!< and its top [m], > z_min_m
  void validate() const;  //!< throws ConfigError
  bool enabled() const { return radius_m > 0.0; }
};

/// Sets every unknown voxel (no block, or weight < min_weight) whose centre lies in the cylinder to
/// free: distance free_distance_m (> the occupied threshold, e.g. the truncation distance) and
/// weight min_weight, so the first real observation outweighs it. Allocates blocks as needed and
/// marks the changed ones (Block::changed). Returns the number of voxels cleared; a non-finite
/// base is refused with std::invalid_argument and changes nothing.
std::size_t clearUnknownAroundBase(Layer* layer, const Vec3d& base_W,
                                   const UnknownClearingConfig& config, float min_weight,
                                   float free_distance_m);

}  // namespace me
