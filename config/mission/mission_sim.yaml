# mission_sim_node: the closed-loop mission simulation (docs/mission_sim_node.md). `world`, `seed`,
# `rate` and `aerial/endurance_s` come from sim_mission.launch's arguments. Units in the names.
physics_rate_hz: 50.0          # drivers, odometry and /tf: make_bag's odometry rate
start_time_s: 1000.0           # /clock at the start (0 would read as "no time" to TF)
status_rate_hz: 1.0            # mission_sim/status per simulated second (and on every change)
map_frame: map
ground:
  lidar_rate_hz: 10.0          # the OS1-64 at 10 Hz, as make_bag
  lidar:                       # its fan: 64 rings over 45 deg (+-22.5), 1024 columns, 0.3-50 m
    beams: 64
    columns: 1024
    vertical_fov_deg: 45.0
    vertical_center_deg: 0.0
    min_range_m: 0.3
    max_range_m: 50.0
  # RGB-D: make_bag's 15 Hz costs ~0.9 of a core (60 ms a frame); 2.5 Hz keeps an image within
  # 0.3 s of every cloud (semantic fusion pairs within max_image_age_s = 0.5 s).
  camera_rate_hz: 2.5
  command: planned_path        # follow the planner's whole path (pure pursuit); or way_point
  command_timeout_s: 5.0       # the planner plans at 2 Hz: 10 missed cycles and the Husky stops
  # Husky A200: 1.0 m/s top speed; 1.5 rad/s turns a 0.55 m track safely on loose ground.
  max_linear_mps: 1.0
  max_angular_radps: 1.5
  max_linear_accel_mps2: 1.0   # full speed within 1 m
  max_angular_accel_radps2: 3.0
  lookahead_m: 0.8             # pure-pursuit carrot: under one body length...
  max_path_deviation_m: 0.1    # ...and nearer at a bend: the path is driven within 0.1 m, not cut
  goal_tolerance_m: 0.3
  turn_in_place_rad: 0.7       # 40 deg: a larger heading error turns on the spot (skid steer)
  heading_gain: 2.0
aerial:
  lidar_rate_hz: 10.0
  lidar_rate_mounted_hz: 2.0   # while riding: enough for its map and co-localization, cheap
  lidar:                       # the drone's own sensor: a near-spherical fan (64 rings over
    beams: 64                  # 170 deg) that sees up a shaft and down a drop. The evaluator reads
    columns: 1024              # this fan (sim_mission.launch); the aerial planner's
    vertical_fov_deg: 170.0    # gain/vertical_fov_rad describes the same sensor: change it too
    vertical_center_deg: 0.0
    min_range_m: 0.3
    max_range_m: 50.0
  odom_in_map: [0.0, 0.0, 0.0, 0.0]  # aerial/odom in map [x, y, z, yaw]: the handoff prior too
  mount_xyz_m: [-0.25, 0.0, 0.55]    # on the Husky's top plate behind the LiDAR mast
  flight_height_m: 1.2         # cruise height above the floor (tunnels are 2.6 m high)
  max_speed_mps: 1.0           # a cautious speed for a 0.5 m drone in a tunnel
  max_vertical_mps: 0.5
  max_accel_mps2: 1.0
  max_yaw_rate_radps: 1.0
  radius_m: 0.25               # RobotModel::aerial(): 0.5 m rotor tip to tip
  clearance_margin_m: 0.1      # kept on top of the radius; the aerial planner keeps 0.4 m
  endurance_s: 480.0           # 8 min of flight: a small drone's battery
  goal_tolerance_m: 0.2
  command: planned_path        # follow the aerial planner's whole path (3D pure pursuit); or way_point
  lookahead_m: 0.3             # carrot along the path: a bend around a slab is flown, not cut
