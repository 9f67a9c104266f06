// ROS parameters → the graph planner's core configuration (HierarchicalPlannerConfig, the TSDF
// adapter and the tsdf_blocks mirror). Names follow the Config fields, grouped by stage, e.g.
// `confidence/w_g`, `local_graph/max_nodes`; see config/ground/planner.yaml.
#pragma once

#include "marsupial_explorer/planning/hierarchical_planner.h"
#include "marsupial_explorer/planning/tsdf_volumetric_map.h"
#include "marsupial_explorer/ros/param_reader.h"
#include "marsupial_explorer/tsdf/tsdf_mirror.h"

namespace me {

struct GraphPlannerParams {
  HierarchicalPlannerConfig planner;
  TsdfVolumetricMap::Config volume;
  TsdfMirror::Config
      mirror;  //!< the tsdf_blocks mirror: its geometry, whether a full map may change it
  /// Validates everything (throws ConfigError naming the parameter).
  void validate();
};

/// Reads every planner parameter that is set (others keep their defaults); `mode` is
/// "ground" or "aerial".
void readPlannerParams(ParamReader* params, GraphPlannerParams* out);

}  // namespace me
