# graph_planner_node on the ground robot (Husky). Values are the core defaults unless said; see
# docs/graph_planner_node.md for every parameter and docs/planner_tuning.md for the weights.
mode: ground
map_frame: map
base_frame: base_link
plan_rate_hz: 2.0              # peers plan at 4 Hz; 2 Hz leaves the 2-core Husky PC headroom
transform_tolerance_s: 0.5     # LiDAR odometry publishes at 10 Hz: five missed updates is stale
max_grid_age_s: 5.0            # the elevation node publishes at 2 Hz
body_above_base_m: 0.6         # base_link on the floor; the root is the body centre (= local_graph node_height_m)
waypoint_lookahead_m: 2.0      # about two Husky lengths: smooth for a pure-pursuit follower
handoff_enabled: true
handoff_distance_m: 1.5        # hand off within this of the zone: the drone rides there first
stall:                         # StallMonitor: a Husky pushing against what the map missed
  timeout_s: 6.0               # 12 cycles without 0.15 m or 0.35 rad of progress
  keepout_ahead_m: 0.5         # keep-out on the path half a body length ahead...
  keepout_radius_m: 0.3        # ...so the next path passes the place at a body width's distance
handoff:
  service: /aerial/handoff_graph
  initial_backoff_s: 0.5
  max_backoff_s: 8.0
  max_attempts: 20
footprint_length_m: 0.99       # Husky bounding box B_G (paper §III-A)
footprint_width_m: 0.67
beyond_floor_ahead_m: 1.0      # Φ past a floor's end (a ledge, a pit): the drone's view 1 m out over the edge...
beyond_floor_pitch_rad: 0.7854 # ...looking down 45°, into the shadow the edge casts for the Husky's LiDAR
overhead:                      # openings overhead (a shaft): the drone's view up into them, a barrier for the Husky
  enabled: true
  ring_inner_m: 1.5            # the ceiling around is read 1.5 and 2.5 m from the node: past a shaft's rim, within a tunnel's half width
  ring_outer_m: 2.5
  min_rise_m: 0.5              # observed air this far above the ceiling around: more than a junction's 0.3 m vault
  max_height_m: 8.0
local_graph:
  half_extent_xy_m: 10.0       # the 20 m box of the paper's experiments
  max_nodes: 600
  root_neighbour_radius_m: 2.5 # a root on unobserved floor that nothing within 1.6 m joins reaches past the OS1's ~1.7 m blind ring at a start (planner_tuning.md)
  node_height_m: 0.6           # body centre above the terrain (Husky 0.39 m tall + clearance)
  collision_radius_m: 0.45     # the Husky half-width 0.335 + margin (mission_sim keeps a 0.385 m disc clear)
  floor_radius_m: 0.55         # footprint swept at the floor: mission_sim's 0.385 m disc + the diagonal cell (0.14 m) it keeps from a wall or step
  floor_max_rise_m: 0.25       # terrain this far above the floor under the edge is in the way (a rock, a wall's foot)
  floor_min_trav: 0.5          # beside a part of the edge on T^g below this (stairs), the confidence decides
  step_edge_cost: 10.0         # an edge whose floor steps by more than floor_rule/max_step_m weighs 10x: paths go round rocks
gain:
  range_m: 10.0                # frustum range for Φ (eq. 5): the OS1's useful range underground
  phi_min: 0.35                # frontier: about a third of the frustum unknown (planner_tuning.md)
confidence:                    # eq. 6–7; calibrated on the simulated worlds, docs/planner_tuning.md
  w_g: 4.0                     # > 0.8·w_s + 1: T^g = 0 (stairs) stays below unknown T^g on gravel
  w_s: 3.0
  w_v: 0.5
  c_crit: 0.975                # σ(3.66): between stairs (≤ 3.5) and unknown-T^g gravel (≥ 3.8)
  lambda: 1.0
  unknown_geometric: 0.5       # unknown terrain is neither safe (1) nor fatal (0)
  unknown_semantic: 0.7        # no camera evidence: 4·0.5 + 3·0.7 = 4.1 > logit(C_crit), a barrier needs evidence
deployment:
  go_threshold: 0.9
  phi_deploy: 0.55             # frontier gain beyond a barrier worth a deployment
  w_confidence: 4.0            # Π_C saturates near 1: a 0.01 difference outweighs 0.08 of Φ
  hysteresis_cycles: 3         # 1.5 s at 2 Hz: one noisy cycle does not flip the decision
  w_commit: 0.2                # the goal followed last cycle: worth 10 m of path (no back and forth)
  commit_radius_m: 1.0
  approach_unobserved: true    # drive nearer to a barrier beyond the elevation map before deciding
  approach_min_m: 1.0          #   (ranked with the confident paths by utility; no false zones)
  zone_setback_m: 0.5          # the zone this far before the barrier's node (1.0 put seed 7's zone 1.47 m back)
  zone_max_unknown: 1.0        # 1 = off; 0.3 kept zones off a pit floor but put short_mission's 2.05 m back
floor_rule:                    # the observed-floor rule (docs/graph_planner_node.md): sent only over observed, continuous floor
  max_step_m: 0.10             # the Husky climbs 0.10 m: a larger fall or rise of the floor ends it (a ledge, a pit, a step, a platform side)
  max_gap_m: 0.5               # unknown floor between floor at one height read as a ring gap; longer is unobserved
  track_offset_m: 0.3          # the wheel tracks are sampled too, this far either side of the path
  reach_ahead_m: 0.5           # the last node's footprint reaches half the Husky's length ahead
  clearance_m: 0.8             # a node is driven to only with this much observed floor beyond it (half length + 0.2 m gap fill + margin)
tsdf:
  voxel_size_m: 0.1            # the tsdf_blocks geometry: must match trav_tsdf_node (config/ground/tsdf.yaml)
  voxels_per_side: 8
  accept_geometry_change: false  # true: a full map of another voxel/block size replaces the mirror's
