# A tunnel that ends at steep stairs (36.5°) up to a gallery that continues beyond and overhangs the
# tunnel, a side branch cut by a pit, and a shaft up to a loft. The ground robot must stop at the
# stairs and at the pit; only the aerial robot can go on. Format: docs/worlds.md.
name: stairs_gallery
description: Tunnel ending at steep stairs up to an overhanging gallery, a pit across a side branch and a shaft to a loft.
seed: 7
start: {position: [2.0, 0.0, 0.0], yaw_deg: 0.0}
tunnels:
  - name: main
    points: [[0, 0, 0], [12, 0, 0], [30, 0, 0]]
    width_m: 4.0
    height_m: 2.6
    wall_roughness_m: 0.08
    floor_material: dirt
  - name: pit_branch
    points: [[12, 0, 0], [12, 22, 0]]
    width_m: 3.5
    height_m: 2.6
    wall_roughness_m: 0.08
    floor_material: dirt
chambers:
  - name: stairwell
    min: [29.0, -2.0, 0.0]
    max: [34.5, 2.0, 6.0]
    floor_material: concrete
  - name: gallery
    min: [24.0, -3.0, 3.0]
    max: [50.0, 3.0, 6.0]
    floor_material: dirt
  - name: loft
    min: [17.0, -2.0, 10.0]
    max: [23.0, 6.0, 12.5]
    floor_material: gravel
shafts:
  - center: [20.0, 0.0]
    z_min: 2.0
    z_max: 10.5
    radius_m: 1.2
stairs:
  - start: [30.0, 0.0, 0.0]
    yaw_deg: 0.0
    rise_m: 0.2
    run_m: 0.27
    count: 15
    width_m: 4.0
    landing_m: 0.45
    material: concrete
pits:
  - name: pit
    center: [12.0, 10.0, 0.0]
    size: [3.5, 2.5]
    depth_m: 2.0
rubble:
  - {shape: box, center: [6.0, 1.3, 0.25], size: [0.8, 0.6, 0.5], yaw_deg: 20}
  - {shape: boulder, center: [17.0, -1.3, 0.1], radius_m: 0.45}
  - {shape: boulder, center: [12.9, 16.0, 0.0], radius_m: 0.5}
  - {shape: box, center: [40.0, 1.5, 3.3], size: [1.0, 1.0, 0.6], yaw_deg: 35}
patches:
  - {name: puddle, material: water, polygon: [[8.0, -1.5], [10.5, -1.5], [10.5, 0.5], [8.0, 0.5]], z_range: [-0.1, 0.1]}
  - {name: stair_foot_gravel, material: gravel, polygon: [[26.0, -2.0], [30.0, -2.0], [30.0, 2.0], [26.0, 2.0]], z_range: [-0.1, 0.1]}
route: [[2.0, 0.0], [12.0, 0.0], [12.0, 7.5], [12.0, 0.5], [28.5, 0.0]]
checkpoints:
  - {name: start_area, position: [4.0, 0.0, 0.0], ground_reachable: true}
  - {name: junction, position: [12.0, 1.5, 0.0], ground_reachable: true}
  - {name: before_pit, position: [12.0, 7.5, 0.0], ground_reachable: true}
  - {name: pit_bottom, position: [12.0, 10.0, -2.0], ground_reachable: false}
  - {name: beyond_pit, position: [12.0, 14.0, 0.0], ground_reachable: false}
  - {name: branch_end, position: [12.0, 21.0, 0.0], ground_reachable: false}
  - {name: tunnel_under_gallery, position: [26.0, 0.0, 0.0], ground_reachable: true}
  - {name: stair_foot, position: [28.5, 0.0, 0.0], ground_reachable: true}
  - {name: on_stairs, position: [32.0, 0.0, 1.6], ground_reachable: false}
  - {name: gallery_over_tunnel, position: [26.0, 0.0, 3.0], ground_reachable: false}
  - {name: gallery_end, position: [48.0, 0.0, 3.0], ground_reachable: false}
  - {name: loft, position: [20.0, 4.0, 10.0], ground_reachable: false}
