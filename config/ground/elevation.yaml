# Elevation map and geometric traversability of the ground robot (Clearpath Husky A200),
# paper §III-A. Read by elevation_mapping_node (private parameters) and the terrain_risk tool.
# Every value has its reason; units are in the names (rad, m, m2).

# --- map (ElevationMap) ---
# 4 cm cells: inside the paper's 1-5 cm range, fine enough for a 0.13 m ground clearance
# while keeping a 10 m map at 62,500 cells (one scan + layers well under 10 ms).
resolution_m: 0.04
# 10 m x 10 m around the robot: the Husky at 1 m/s has 5 s of look-ahead in any direction,
# longer than the local planner's horizon; beyond that the 64-beam LiDAR is too sparse anyway.
length_x_m: 10.0
length_y_m: 10.0
# Points within 0.4 m of the sensor hit the robot's own top plate and arch.
min_range_m: 0.4
# The map reaches 7.1 m (corner) from the centre; 12 m keeps every point that can land in it.
max_range_m: 12.0
# Height sigma at zero range: Ouster/Velodyne-class range noise of about 1 cm.
noise_base_m: 0.01
# Sigma grows 2 mm per metre: beam divergence and grazing incidence smear far hits.
noise_per_range: 0.002
# A cell never becomes more certain than 1 mm sigma, so it can still follow real change.
min_variance_m2: 1.0e-6
# Points farther than 3 sigma from the cell's height are outliers (dust, rain, robot parts).
mahalanobis_threshold: 3.0
# Each gated point adds (3 mm)^2 to the cell's variance (Fankhauser's multi-height noise), so
# a moved obstacle or a stale height is replaced after a few consistent measurements.
gated_variance_inflation_m2: 1.0e-5
# Tunnels have ceilings: only points in a band around the robot's ground count.
use_height_band: true
# 1 m below the robot's ground: descending ramps and stairs stay visible.
band_min_m: -1.0
# 1 m above ground: over the Husky's 0.4 m height plus climbing margin, far below a 2 m+
# tunnel ceiling or overhang, which must never land in the map.
band_max_m: 1.0

# --- risk (TerrainRisk, paper eq. 1) ---
# Plane-fit window of 0.4 m: about the Husky's wheel base / 1.3, the scale over which the
# chassis tilts; 11 cells at 4 cm.
plane_window_m: 0.4
# Step window of 0.3 m: a wheel's diameter (0.33 m): an edge the wheel has to climb at once.
step_window_m: 0.3
# At least 30 % of a window must be known, else the cell stays unknown (not 0, not 1).
min_known_fraction: 0.3
# Known cells must spread over both axes (0.1 cell^2 per point) or the slope is undefined.
min_spread_cells2: 0.1
# A window that fails those two rules is fitted once more at twice the size (still O(1) with
# summed-area tables): far, sparse scan lines get a slope instead of staying unknown.
retry_wider_window: true
# 25 degrees: the Husky's rated climb on loose ground with margin (it is rated for about 30).
s_crit_rad: 0.436
# 5 cm residual spread: rubble the 0.33 m wheels roll over but that shakes the sensors.
r_crit_m: 0.05
# 13 cm: the Husky's ground clearance; a higher step hits the chassis.
h_crit_m: 0.13
# Slope weighs most: it is the term that tips the robot; weights must sum to 1.
w_s: 0.4
# Roughness: slows the robot and blurs the maps, less critical than tipping.
w_r: 0.3
# Step height: below h_crit the wheels climb it, but it still costs.
w_h: 0.3

# --- footprint (FootprintQuery) ---
# The Husky A200's outer dimensions: 0.99 m long, 0.67 m wide (bounding box B_G).
footprint_length_m: 0.99
footprint_width_m: 0.67
