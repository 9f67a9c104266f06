// ROS parameters → the graph planner's core configuration (HierarchicalPlannerConfig, the TSDF
// adapter and the mirrored layer). Names follow the Config fields, grouped by stage, e.g.
// `confidence/w_g`, `local_graph/max_nodes`; see config/ground/planner.yaml.
#pragma once

#include "marsupial_explorer/planning/hierarchical_planner.h"
#include "marsupial_explorer/planning/tsdf_volumetric_map.h"
#include "marsupial_explorer/ros/param_reader.h"
#include "marsupial_explorer/tsdf/layer.h"

namespace me {

struct GraphPlannerParams {
  HierarchicalPlannerConfig planner;
  TsdfVolumetricMap::Config volume;
  Layer::Config layer;  //!< the mirror's geometry until a full map arrives
  /// Validates everything (throws ConfigError naming the parameter).
  void validate();
};

/// Reads every planner parameter that is set (others keep their defaults); `mode` is
/// "ground" or "aerial".
void readPlannerParams(ParamReader* params, GraphPlannerParams* out);

}  // namespace me
