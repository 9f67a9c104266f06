# graph_handoff_node (aerial side of the handoff, docs/graph_handoff_node.md).
map_frame: map                # the ground robot's world frame: graphs and ground scans arrive in it
aerial_frame: aerial/odom     # the aerial planner's frame: accepted graphs are published in it
# T_map_aerialodom: [0.0, 0.0, 0.0, 0.0]   # [x, y, z, yaw] prior until co-localization succeeds
use_tf: false                 # else look map -> aerial_frame up in TF when not co-localized
publish_tf: true              # broadcast a co-localization result as the static TF map -> aerial/odom
max_scan_age_s: 30.0          # the aerial scan used to co-localize is at most this old [s]
scan_queue_size: 5            # aerial scans held while their TF has not arrived (> 0)
remembered_ids: 1024          # handoff ids whose answer is kept (idempotence)
limits:
  max_nodes: 5000
  max_edges: 20000
  max_abs_coordinate_m: 10000.0
colocalizer:                  # ScanColocalizer (docs/graph_handoff_node.md, docs/benchmarks.md)
  # Chosen on simulated two-robot scans (test_colocalize_sim, 20 cases in two shipped worlds,
  # docs/graph_handoff_node.md): the two robots see the tunnel from different heights and poses, so the
  # features must be finer and the matches not mutual, and the point-to-point RMSE of two
  # different samplings is only below accept_rmse_m on a 0.2 m grid (0.4 m: 0.15-0.18 m when
  # aligned). With the core defaults (1.0 / 2.0 / 3.5 m, mutual, 0.4 m) 5 of 20 passed.
  max_range_m: 45.0
  feature_voxel_size_m: 0.6
  normal_radius_m: 1.2
  feature_radius_m: 2.5
  mutual_matches: false
  ransac_max_iterations: 50000
  ransac_confidence: 0.9999
  ransac_inlier_distance_m: 1.5
  ransac_edge_similarity: 0.9
  ransac_min_inliers: 6
  voxel_size_m: 0.2
  gicp_max_correspondence_m: 1.0
  gicp_iterations: 30
  inlier_distance_m: 0.3
  accept_inlier_fraction: 0.5
  accept_rmse_m: 0.15
  min_points: 200
