// Openings overhead (shafts): where the observed air above a ground node rises through
// the ceiling the ground robot has observed around it, into space it has not observed. Only the
// aerial robot can explore up there, and the ground robot's level LiDAR view from under the
// opening never will: the node is a frontier of the aerial robot's, a barrier for the ground
// robot (docs/graph_planner_node.md, "Openings overhead"). The rule needs an observed ceiling
// around the column, so that a ceiling the LiDAR has simply not seen yet (above the start, in a
// hall taller than the sensor reaches) is not an opening. Thread-safe (pure).
#pragma once

#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/planning/map_interfaces.h"

#include <optional>

namespace me {

struct OverheadOpeningConfig {
  bool enabled = true;  //!< false: no node is an opening
  //! the ceiling around a node is read in the columns of two rings this far from it [m]
  //! (0 < inner <= outer): beyond the rim of a shaft, within a tunnel's half width
  double ring_inner_m = 1.5;
  double ring_outer_m = 2.5;
  int ring_directions = 8;  //!< columns per ring, >= 3
  //! at least this many ring columns, and this fraction of the ring columns that stand in
  //! observed air at the node's height, have an observed ceiling
  int min_ceiling_columns = 3;
  double min_ceiling_fraction = 0.6;  //!< in (0, 1]
  //! the node's column must hold observed air this far above the median ceiling around [m],
  //! > 0: above the 0.3 m a junction's vault rises over its tunnels
  double min_rise_m = 0.5;
  double max_height_m = 8.0;  //!< columns are read this far above the node [m], > 0
  double max_gap_m = 0.2;     //!< unobserved voxels inside a column's air (LiDAR sparsity) [m]
  void validate() const;      //!< throws ConfigError
};

/// An opening above a node: the ceiling around it and the observed air above it.
struct OverheadOpening {
  double ceiling_m = 0.0;   //!< median height of the observed ceiling around [m]
  double air_top_m = 0.0;   //!< top of the observed air in the node's column [m]
  int ceiling_columns = 0;  //!< ring columns with an observed ceiling
  int air_columns = 0;      //!< ring columns standing in observed air at the node's height
};

/// The opening above `node` (a point in observed air, e.g. a ground node's body centre), or
/// nullopt: no observed air above it, no observed ceiling around it, or its air ends within
/// min_rise_m of that ceiling (the ceiling over it is closed as far as the map knows).
std::optional<OverheadOpening> overheadOpening(const Vec3d& node, const VolumetricMap& volume,
                                               const OverheadOpeningConfig& config);

}  // namespace me
