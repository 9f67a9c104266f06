# semantic_fusion_node parameters (docs/semantic_fusion_node.md). Units in the names.
# Backend: label_image (a label topic + label map) until the trained network ships in models/;
# then segmenter: onnx with segmenter_config pointing at its YAML.
segmenter: label_image
world_frame: map
max_image_age_s: 0.5        # a cloud pairs with the newest image set at most this far in time
depth_scale_m: 0.001        # 16UC1 depth in millimetres
tf_timeout_s: 0.1
sync_queue_size: 10
diagnostics_period_s: 1.0
min_confidence: 0.0         # pixels with a lower segmenter confidence get no class
normals:
  smoothing_radius_px: 3
  difference_radius_px: 3
  min_valid_fraction: 0.5
  min_depth_m: 0.1
  max_depth_m: 20.0
  max_depth_jump_rel: 0.25
alpha:                      # paper eq. 2: T^s = alpha * exp(-theta / alpha), per class
  untraversable: 0.0
  undesirable: 0.2
  rough: 0.6
  optimal: 1.0
projection:
  min_range_m: 0.2
  occlusion_tolerance_m: 0.15
  occlusion_tolerance_rel: 0.03
  occlusion_without_depth: true
