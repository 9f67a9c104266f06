# graph_planner_node on the aerial robot (mode aerial, paper §IV-B): it explores beyond the
# barrier in its own frame from the unified graph graph_handoff_node publishes. Values are the
# core defaults unless said; docs/graph_planner_node.md lists every parameter.
mode: aerial
map_frame: aerial/odom         # the frame graph_handoff_node publishes unified_graph in
base_frame: aerial/base_link
plan_rate_hz: 2.0              # as the ground planner: the drone computer is as small
transform_tolerance_s: 0.5     # LiDAR odometry at 10 Hz: five missed updates is stale
waypoint_lookahead_m: 2.0
handoff_enabled: false         # the aerial robot receives handoffs, it does not send them
stall:
  timeout_s: 0.0               # off: the drone's body sphere sees all around it, nothing hides below
footprint_length_m: 0.5        # RobotModel::aerial(): 0.5 m diameter
footprint_width_m: 0.5
local_graph:
  half_extent_xy_m: 10.0       # the same 20 m box as the ground robot
  half_extent_z_m: 6.0         # 12 m tall: up a shaft the drone's fan sees to its top
  attempts_per_node: 12        # twice the ground's: the taller box is mostly rock
  passage_width_m: 2.0         # where the drone's centre cannot move 2 m across (a shaft of up to
                               # ~3 m, wall to wall), nodes follow the passage: uniform samples left
                               # gaps in a shaft's column (held-out 2078 turned back under its top)
  max_nodes: 600
  collision_radius_m: 0.5      # half the diameter + 10 cm margin + 15 cm for the 0.1 m voxels and control error
gain:
  range_m: 10.0
  vertical_fov_rad: 2.967      # 170 deg: the drone's fan (mission_sim.yaml aerial/lidar), up a shaft
  phi_min: 0.2                 # a fifth of the 170 deg view unknown (the ground's level third, 0.35
                               # of 60 deg, is 0.12 of it); the top of a shaft's observed column
                               # scores 0.28-0.36 (docs/planner_tuning.md, "The drone in a shaft")
deployment:
  w_commit: 0.2                # the goal followed last cycle: worth 10 m of path (no back and forth)
  commit_radius_m: 1.0
tsdf:
  voxel_size_m: 0.1            # the tsdf_blocks geometry: must match trav_tsdf_node (config/aerial/tsdf.yaml)
  voxels_per_side: 8
  accept_geometry_change: false  # true: a full map of another voxel/block size replaces the mirror's
