# A multi-branched, cluttered tunnel network: a hub chamber with three branches, a second junction,
# rough walls, rubble and pillars, material patches and a gently rising branch. Every branch end is
# drivable for the ground robot. Format: docs/worlds.md.
name: tunnel_junction
description: Hub with five drivable branches, rough walls, rubble, pillars and floor patches.
seed: 11
start: {position: [3.0, 0.0, 0.0], yaw_deg: 0.0}
junctions:
  - {center: [0.0, 0.0, 0.0], radius_m: 4.5, height_m: 3.5, floor_material: dirt}
tunnels:
  - name: east
    points: [[0, 0, 0], [20, 0, 0], [30, 5, 0]]
    width_m: 4.0
    height_m: 3.0
    wall_roughness_m: 0.12
    floor_material: asphalt
  - name: north
    points: [[0, 0, 0], [-5, 15, 0], [-5, 28, 0]]
    width_m: 3.5
    height_m: 2.8
    wall_roughness_m: 0.12
  - name: west
    points: [[0, 0, 0], [-18, -6, 0]]
    width_m: 4.0
    height_m: 3.0
    wall_roughness_m: 0.10
  - name: south_rising
    points: [[0, 0, 0], [8, -14, 0], [8, -24, 1.5]]
    width_m: 3.5
    height_m: 2.8
    wall_roughness_m: 0.10
  - name: east_spur
    points: [[20, 0, 0], [22, 14, 0]]
    width_m: 3.5
    height_m: 2.8
    wall_roughness_m: 0.12
rubble:
  - {shape: pillar, center: [-1.5, 2.0, 0.0], radius_m: 0.4, height_m: 3.5}
  - {shape: pillar, center: [1.8, -2.6, 0.0], radius_m: 0.35, height_m: 3.5}
  - {shape: box, center: [9.0, 1.4, 0.3], size: [1.0, 0.7, 0.6], yaw_deg: 15}
  - {shape: box, center: [14.0, -1.3, 0.2], size: [0.6, 0.6, 0.4], yaw_deg: -30}
  - {shape: boulder, center: [25.0, 3.6, 0.1], radius_m: 0.5}
  - {shape: boulder, center: [-3.6, 10.0, 0.0], radius_m: 0.45}
  - {shape: box, center: [-4.0, 21.0, 0.25], size: [0.8, 0.9, 0.5], yaw_deg: 40}
  - {shape: boulder, center: [-10.0, -4.6, 0.0], radius_m: 0.5}
  - {shape: box, center: [-14.0, -4.0, 0.2], size: [0.5, 0.5, 0.4], yaw_deg: 10}
  - {shape: boulder, center: [5.5, -10.2, 0.0], radius_m: 0.4}
  - {shape: box, center: [21.6, 8.0, 0.3], size: [0.8, 0.8, 0.6], yaw_deg: 5}
patches:
  - {name: west_gravel, material: gravel, polygon: [[-6, -0.5], [-12, -2.5], [-13, -6.5], [-7, -4.5]]}
  - {name: north_sand, material: sand, polygon: [[-7, 17], [-3, 17], [-3, 24], [-7, 24]]}
  - {name: east_puddle, material: water, polygon: [[16, -1.5], [18.5, -1.5], [18.5, 0.8], [16, 0.8]]}
  - {name: spur_ice, material: ice, polygon: [[19.5, 4], [23, 4], [23, 7], [19.5, 7]]}
route: [[3.0, 0.0], [19.5, 0.0], [21.5, 12.0], [20.0, 0.5], [1.0, 0.5], [-4.5, 14.5], [-5.0, 26.0]]
checkpoints:
  - {name: hub, position: [0.5, 0.5, 0.0], ground_reachable: true}
  - {name: east_end, position: [29.5, 4.7, 0.0], ground_reachable: true}
  - {name: north_end, position: [-5.0, 27.0, 0.0], ground_reachable: true}
  - {name: west_end, position: [-17.0, -5.6, 0.0], ground_reachable: true}
  - {name: south_end, position: [8.0, -23.0, 1.35], ground_reachable: true}
  - {name: spur_end, position: [21.8, 13.0, 0.0], ground_reachable: true}
