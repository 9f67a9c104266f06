# A short tunnel that ends at steep stairs (36.5°) up to a small gallery: stairs_gallery's barrier
# without its long approach, side branch and shaft. The closed-loop mission on it takes about two
# simulated minutes: the short-mission rostest (test/mission/short_mission.test). Format:
# docs/worlds.md.
name: stairs_short
description: Short tunnel ending at steep stairs up to a small gallery; the mission rostest's world.
seed: 3
start: {position: [2.0, 0.0, 0.0], yaw_deg: 0.0}
tunnels:
  - name: main
    points: [[0, 0, 0], [12, 0, 0]]
    width_m: 4.0
    height_m: 2.6
    wall_roughness_m: 0.08
    floor_material: dirt
chambers:
  - name: stairwell
    min: [11.0, -2.0, 0.0]
    max: [16.5, 2.0, 6.0]
    floor_material: concrete
  - name: gallery
    min: [10.0, -3.0, 3.0]
    max: [24.0, 3.0, 6.0]
    floor_material: dirt
stairs:
  - start: [12.0, 0.0, 0.0]
    yaw_deg: 0.0
    rise_m: 0.2
    run_m: 0.27
    count: 15
    width_m: 4.0
    landing_m: 0.45
    material: concrete
patches:
  - {name: stair_foot_gravel, material: gravel, polygon: [[9.0, -2.0], [12.0, -2.0], [12.0, 2.0], [9.0, 2.0]], z_range: [-0.1, 0.1]}
checkpoints:
  - {name: start_area, position: [4.0, 0.0, 0.0], ground_reachable: true}
  - {name: stair_foot, position: [11.0, 0.0, 0.0], ground_reachable: true}
  - {name: stair_top, position: [16.5, 0.0, 3.0], ground_reachable: false}
  - {name: gallery_over_tunnel, position: [10.5, 0.0, 3.0], ground_reachable: false}
  - {name: gallery_end, position: [23.0, 0.0, 3.0], ground_reachable: false}
