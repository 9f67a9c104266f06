#include "marsupial_explorer/ros/planner_params.h"

#include "marsupial_explorer/common/config_check.h"

namespace me {

void GraphPlannerParams::validate() {
  planner.validate();
  volume.validate();
  mirror.validate();
}

void readPlannerParams(ParamReader* p, GraphPlannerParams* out) {
  HierarchicalPlannerConfig& c = out->planner;
  std::string mode = plannerModeName(c.mode);
  p->optional("mode", &mode);
  checkOneOf(mode, {"ground", "aerial"}, "mode");
  c.mode = mode == "aerial" ? PlannerMode::kAerial : PlannerMode::kGround;
  c.local_graph.mode = c.mode;  // the local graph samples for the same robot

  LocalGraphConfig& l = c.local_graph;
  int seed = static_cast<int>(l.seed);
  p->optional("local_graph/half_extent_xy_m", &l.half_extent_xy_m)
      .optional("local_graph/half_extent_z_m", &l.half_extent_z_m)
      .optional("local_graph/max_nodes", &l.max_nodes)
      .optional("local_graph/attempts_per_node", &l.attempts_per_node)
      .optional("local_graph/min_node_spacing_m", &l.min_node_spacing_m)
      .optional("local_graph/neighbour_radius_m", &l.neighbour_radius_m)
      .optional("local_graph/root_neighbour_radius_m", &l.root_neighbour_radius_m)
      .optional("local_graph/max_neighbours", &l.max_neighbours)
      .optional("local_graph/collision_radius_m", &l.collision_radius_m)
      .optional("local_graph/node_height_m", &l.node_height_m)
      .optional("local_graph/max_edge_slope_rad", &l.max_edge_slope_rad)
      .optional("local_graph/sample_lattice_m", &l.sample_lattice_m)
      .optional("local_graph/passage_width_m", &l.passage_width_m)
      .optional("local_graph/floor_radius_m", &l.floor.radius_m)
      .optional("local_graph/floor_max_rise_m", &l.floor.max_rise_m)
      .optional("local_graph/floor_min_trav", &l.floor.min_trav)
      .optional("local_graph/step_edge_cost", &l.step_edge_cost)
      .optional("local_graph/seed", &seed);
  check(seed, GE, 0, "local_graph/seed");
  l.seed = static_cast<std::uint32_t>(seed);

  GainEvaluatorConfig& g = c.gain;
  p->optional("gain/w_unknown", &g.gain.w_unknown)
      .optional("gain/w_free", &g.gain.w_free)
      .optional("gain/w_occupied", &g.gain.w_occupied)
      .optional("gain/phi_min", &g.gain.phi_min)
      .optional("gain/sensor_height_m", &g.sensor_height_m)
      .optional("gain/cache_cell_m", &g.cache_cell_m);
  FrustumConfig& f = out->volume.frustum;
  p->optional("gain/horizontal_fov_rad", &f.horizontal_fov_rad)
      .optional("gain/vertical_fov_rad", &f.vertical_fov_rad)
      .optional("gain/range_m", &f.max_range_m)
      .optional("gain/subsample_m", &f.subsample_m);
  g.sensor_range_m = f.max_range_m;
  c.global_graph.phi_min = g.gain.phi_min;

  p->optional("clustering/dtw_threshold_m", &c.clustering.dtw_threshold_m)
      .optional("clustering/resample_spacing_m", &c.clustering.resample_spacing_m);

  ConfidenceConfig& k = c.confidence;
  p->optional("confidence/w_g", &k.w_g)
      .optional("confidence/w_s", &k.w_s)
      .optional("confidence/w_v", &k.w_v)
      .optional("confidence/c_crit", &k.c_crit)
      .optional("confidence/lambda", &k.lambda)
      .optional("confidence/unknown_geometric", &k.unknown_geometric)
      .optional("confidence/unknown_semantic", &k.unknown_semantic);

  // The flat deployment/ keys stay as they were; the approach_* and zone_* ones fill the nested
  // approach policy and zone placement configs.
  DeploymentDetectorConfig& d = c.deployment;
  p->optional("deployment/go_threshold", &d.go_threshold)
      .optional("deployment/phi_deploy", &d.phi_deploy)
      .optional("deployment/w_confidence", &d.w_confidence)
      .optional("deployment/w_gain", &d.w_gain)
      .optional("deployment/w_length", &d.w_length)
      .optional("deployment/hysteresis_cycles", &d.hysteresis_cycles)
      .optional("deployment/w_commit", &d.w_commit)
      .optional("deployment/commit_radius_m", &d.commit_radius_m)
      .optional("deployment/approach_unobserved", &d.approach.unobserved)
      .optional("deployment/approach_min_m", &d.approach.min_m)
      .optional("deployment/zone_setback_m", &d.zone.setback_m)
      .optional("deployment/zone_max_unknown", &d.zone.max_unknown);

  FloorRuleConfig& fr = c.floor_rule;
  p->optional("floor_rule/step_m", &fr.step_m)
      .optional("floor_rule/max_gap_m", &fr.max_gap_m)
      .optional("floor_rule/max_step_m", &fr.max_step_m)
      .optional("floor_rule/track_offset_m", &fr.track_offset_m)
      .optional("floor_rule/reach_ahead_m", &fr.reach_ahead_m)
      .optional("floor_rule/clearance_m", &fr.clearance_m);

  OverheadOpeningConfig& o = c.overhead;
  p->optional("overhead/enabled", &o.enabled)
      .optional("overhead/ring_inner_m", &o.ring_inner_m)
      .optional("overhead/ring_outer_m", &o.ring_outer_m)
      .optional("overhead/ring_directions", &o.ring_directions)
      .optional("overhead/min_ceiling_columns", &o.min_ceiling_columns)
      .optional("overhead/min_ceiling_fraction", &o.min_ceiling_fraction)
      .optional("overhead/min_rise_m", &o.min_rise_m)
      .optional("overhead/max_height_m", &o.max_height_m)
      .optional("overhead/max_gap_m", &o.max_gap_m);

  int max_frontiers = static_cast<int>(c.global_graph.max_frontiers);
  p->optional("global_graph/trajectory_spacing_m", &c.global_graph.trajectory_spacing_m)
      .optional("global_graph/frontier_merge_radius_m", &c.global_graph.frontier_merge_radius_m)
      .optional("global_graph/link_radius_m", &c.global_graph.link_radius_m)
      .optional("global_graph/max_frontiers", &max_frontiers);
  check(max_frontiers, GT, 0, "global_graph/max_frontiers");
  c.global_graph.max_frontiers = static_cast<std::size_t>(max_frontiers);

  p->optional("footprint_length_m", &c.footprint_length_m)
      .optional("footprint_width_m", &c.footprint_width_m)
      .optional("shortcut_radius_m", &c.shortcut_radius_m)
      .optional("max_frontier_paths", &c.max_frontier_paths)
      .optional("eval_spacing_m", &c.eval_spacing_m)
      .optional("beyond_floor_ahead_m", &c.beyond_floor_ahead_m)
      .optional("beyond_floor_pitch_rad", &c.beyond_floor_pitch_rad);

  TsdfVolumetricMap::Config& v = out->volume;
  p->optional("tsdf/unknown_is_occupied", &v.queries.unknown_is_occupied)
      .optional("tsdf/min_weight", &v.queries.state.min_weight)
      .optional("tsdf/occupied_distance_voxels", &v.queries.state.occupied_distance_voxels)
      .optional("tsdf/band_below_m", &v.band_below_m)
      .optional("tsdf/band_above_m", &v.band_above_m)
      .optional("tsdf/revision_cell_m", &v.revision_cell_m)
      .optional("tsdf/surface_search_m", &v.surface_search_m)
      .optional("tsdf/voxel_size_m", &out->mirror.layer.voxel_size_m)
      .optional("tsdf/voxels_per_side", &out->mirror.layer.voxels_per_side)
      .optional("tsdf/accept_geometry_change", &out->mirror.accept_geometry_change);
}

}  // namespace me
