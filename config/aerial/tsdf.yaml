# TSDF of the aerial robot (paper §III-B, DESIGN.md §5.3): the same map as the ground robot's
# (config/ground/tsdf.yaml gives the reasons of the shared values), built from the drone's plain
# LiDAR (no camera, no T^s) in its own odometry frame. Read by trav_tsdf_node in aerial.launch.

# --- frames and input ---
# The aerial planner's frame (DESIGN.md §3): tied to map by co-localization, not by this node.
world_frame: aerial/odom
# Rays start at the drone's LiDAR.
sensor_frame: aerial/lidar
# Raw lidar/points (x y z): the drone has no semantic fusion.
use_traversability: false
# A 10 Hz LiDAR: wait up to two scan periods for TF before dropping a cloud (counted).
tf_timeout_s: 0.2
# Range image of an unorganised cloud: a 64 x 1024 Ouster. Organised clouds use their own
# height x width.
image_rows: 64
image_cols: 1024

# --- map (Layer) ---
# 0.1 m voxels: the issue's target resolution; a 0.13 m ground clearance is still resolved by
# the elevation map (4 cm), the TSDF is for 3D planning and T^s of surfaces.
voxel_size_m: 0.1
# 8^3 voxels = 0.8 m blocks: small enough that a tunnel allocates few empty voxels, large
# enough that the hash map stays small (16 bytes/voxel + ~0.1 byte block overhead).
voxels_per_side: 8

# --- integration (TsdfIntegrator) ---
# projective: each voxel of the observed blocks projected into the range image (fast, no
# gaps between rays); ray: voxblox-style grouped ray casting (the reference).
method: projective
# 3 voxels each side of the surface: enough for noisy returns at 20 m, thin walls survive.
truncation_distance_m: 0.3
# Caps fused weights so that a changed scene is re-learned within a few hundred scans.
max_weight: 10000.0
# Weight 1/range^2: far returns are noisier (beam divergence).
distance_weighting: true
# voxblox's linear drop-off of the weight behind the surface.
behind_surface_dropoff: true
# Point-to-plane distances with the pixel's normal and |cos(incidence)| weights: exact
# distances on the floor seen at grazing angles.
incidence_correction: true
# T^s only from updates within 1 voxel of the surface (paper: only occupied voxels carry it).
traversability_band_voxels: 1.0
# Ray method only: returns ending in one voxel are cast once.
group_rays: true
# A voxel with less weight is unknown (a 20 m return has weight 1/400 = 2.5e-3).
state/min_weight: 1.0e-4
# A voxel whose fused distance is below half a voxel is occupied (the surface crosses it).
state/occupied_distance_voxels: 0.5

# --- range image (RangeImage) ---
# 20 m: the issue's target range; farther Ouster returns are sparse and noisy.
max_range_m: 20.0
# Nearer returns hit the drone's own arms and propeller guards (0.5 m diameter).
min_range_m: 0.3
# Rays with no return (open galleries) clear free space ...
allow_clearing: true
# ... up to 10 m only, where a missing return surely means free space.
clearing_range_m: 10.0
# Neighbours whose ranges differ more are different surfaces: no normal across edges.
max_normal_jump_m: 0.3
# Empty pixels next to returns are free up to their nearest neighbour's range minus a margin.
fill_empty_pixels: true
fill_margin_m: 0.3
# Normals are trusted down to 84 deg incidence (the floor far ahead); weights clamp there.
min_incidence_cos: 0.1

# --- publishing ---
# 2 Hz changed blocks for the planners' mirrors and occupied voxels for rviz.
publish_rate_hz: 2.0
# The marching-cubes mesh costs ~100 ms on a big map: every 5 s is enough for an operator.
mesh_rate_hz: 0.2
# 1 Hz diagnostics, the diagnostic_aggregator convention.
diagnostics_rate_hz: 1.0
