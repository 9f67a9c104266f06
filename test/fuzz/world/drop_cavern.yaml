# A tunnel that bends (north, then north-east, then east) past a puddle over half its width, a
# boulder, a dead-end side branch and a 2.1 m narrows, and ends at a 3.5 m drop into a cavern whose
# lower tunnel goes on east. The ground robot must stop before the ledge (a negative obstacle: the
# floor ends) and deploy the drone there; only the drone can go on. Format: docs/worlds.md.
name: drop_cavern
description: Bending tunnel ending at a 3.5 m drop into a cavern with a lower tunnel beyond.
seed: 11
start: {position: [0.0, 1.0, 0.0], yaw_deg: 90.0}
tunnels:
  - name: main
    points: [[0, 0, 0], [0, 12, 0], [7, 19, 0], [20, 19, 0]]
    width_m: 4.0
    height_m: 3.0
    wall_roughness_m: 0.08
    floor_material: dirt
  - name: dead_end
    points: [[0, 12, 0], [-8, 12, 0]]
    width_m: 3.5
    height_m: 2.6
    wall_roughness_m: 0.08
    floor_material: gravel
  - name: lower
    points: [[34, 19, -3.5], [46, 19, -3.5]]
    width_m: 4.0
    height_m: 3.0
    wall_roughness_m: 0.08
    floor_material: dirt
chambers:
  - name: cavern
    min: [20.0, 12.0, -3.5]
    max: [34.0, 26.0, 3.0]
    floor_material: gravel
rubble:
  - {shape: boulder, center: [1.3, 9.0, 0.1], radius_m: 0.45}
  - {shape: box, center: [13.0, 17.475, 1.5], size: [1.5, 0.95, 3.0], material: rock}
  - {shape: box, center: [13.0, 20.525, 1.5], size: [1.5, 0.95, 3.0], material: rock}
patches:
  - {name: puddle, material: water, polygon: [[-2.0, 4.0], [0.0, 4.0], [0.0, 7.0], [-2.0, 7.0]], z_range: [-0.1, 0.1]}
route: [[0.0, 1.0], [0.0, 12.0], [7.0, 19.0], [18.0, 19.0]]
checkpoints:
  - {name: start_area, position: [0.0, 2.0, 0.0], ground_reachable: true}
  - {name: dead_end, position: [-7.0, 12.0, 0.0], ground_reachable: true}
  - {name: narrows, position: [13.0, 19.0, 0.0], ground_reachable: true}
  - {name: before_ledge, position: [18.0, 19.0, 0.0], ground_reachable: true}
  - {name: cavern_floor, position: [27.0, 19.0, -3.5], ground_reachable: false}
  - {name: lower_tunnel, position: [44.0, 19.0, -3.5], ground_reachable: false}
