# A hall with ramps of 10°, 20°, 30° and 35° (each with its own material and a platform on top) and
# flat patches of every material, plus a 0.15 m step: ground truth for semantic and geometric
# traversability tests. The ground robot (max 25°, max step 0.10 m) can take the 10° and 20° ramps
# only. Format: docs/worlds.md.
name: mixed_terrain
description: Ramps of 10-35 degrees and patches of every material in one hall.
seed: 5
start: {position: [1.0, 9.5, 0.0], yaw_deg: 0.0}
chambers:
  - {name: hall, min: [-2.0, -1.0, 0.0], max: [38.0, 22.0, 6.0], floor_material: dirt}
ramps:
  - {name: ramp10, start: [4.0, 2.0, 0.0], yaw_deg: 0.0, slope_deg: 10.0, length_m: 5.0, width_m: 3.0, material: asphalt}
  - {name: ramp20, start: [4.0, 7.0, 0.0], yaw_deg: 0.0, slope_deg: 20.0, length_m: 5.0, width_m: 3.0, material: gravel}
  - {name: ramp30, start: [4.0, 12.5, 0.0], yaw_deg: 0.0, slope_deg: 30.0, length_m: 5.0, width_m: 3.0, material: sand}
  - {name: ramp35, start: [4.0, 17.5, 0.0], yaw_deg: 0.0, slope_deg: 35.0, length_m: 5.0, width_m: 3.0, material: dirt}
rubble:
  # Platforms on top of the ramps (top heights 5·tan(slope)).
  - {shape: box, center: [10.0, 2.0, 0.3408], size: [2.0, 3.0, 1.0816], material: asphalt}
  - {shape: box, center: [10.0, 7.0, 0.8099], size: [2.0, 3.0, 2.0198], material: gravel}
  - {shape: box, center: [10.0, 12.5, 1.3434], size: [2.0, 3.0, 3.0868], material: sand}
  - {shape: box, center: [10.0, 17.5, 1.6506], size: [2.0, 3.0, 3.7012], material: dirt}
  # A 0.15 m step (above the robot's 0.10 m).
  - {shape: box, center: [33.0, 17.0, 0.075], size: [4.0, 4.0, 0.15], material: concrete}
patches:
  - {name: asphalt, material: asphalt, polygon: [[15, 0], [20, 0], [20, 8], [15, 8]], z_range: [-0.1, 0.1]}
  - {name: gravel, material: gravel, polygon: [[20, 0], [25, 0], [25, 8], [20, 8]], z_range: [-0.1, 0.1]}
  - {name: sand, material: sand, polygon: [[25, 0], [30, 0], [30, 8], [25, 8]], z_range: [-0.1, 0.1]}
  - {name: water, material: water, polygon: [[15, 12], [22, 12], [22, 20], [15, 20]], z_range: [-0.1, 0.1]}
  - {name: ice, material: ice, polygon: [[24, 12], [30, 12], [30, 20], [24, 20]], z_range: [-0.1, 0.1]}
route: [[1.0, 9.5], [3.0, 9.5], [3.0, 4.5], [13.0, 4.5], [13.0, 9.5], [35.0, 9.5], [35.0, 4.0], [16.0, 4.0], [16.0, 16.0], [29.0, 16.0]]
checkpoints:
  - {name: start_area, position: [1.5, 9.5, 0.0], ground_reachable: true}
  - {name: ramp10_mid, position: [6.5, 2.0, 0.4408], ground_reachable: true}
  - {name: ramp20_mid, position: [6.5, 7.0, 0.9099], ground_reachable: true}
  - {name: platform20, position: [10.0, 7.0, 1.8198], ground_reachable: true}
  - {name: ramp30_mid, position: [6.5, 12.5, 1.4434], ground_reachable: false}
  - {name: platform35, position: [10.0, 17.5, 3.5012], ground_reachable: false}
  - {name: water, position: [18.0, 16.0, 0.0], ground_reachable: true}
  - {name: ice, position: [27.0, 16.0, 0.0], ground_reachable: true}
  - {name: step_top, position: [33.0, 17.0, 0.15], ground_reachable: false}
