# A 2.5D traversability map (paper §III-A): elevation and geometric risk layers.
# Layers are row-major: index = iy * size_x + ix, cell (0,0) has its corner at `origin`.
# NaN in any layer means unknown.
std_msgs/Header header
float64 resolution_m           # cell edge length [m]
geometry_msgs/Point origin     # corner of cell (0,0) in header.frame_id [m]
uint32 size_x                  # cells along x
uint32 size_y                  # cells along y
float32[] elevation            # terrain height [m]
float32[] variance             # height variance [m^2]
float32[] slope_rad            # slope s [rad]
float32[] roughness_m          # roughness r [m]
float32[] step_m               # step height h [m]
float32[] risk                 # risk R (paper eq. 1), >= 0
float32[] traversability       # geometric traversability T^g in [0, 1]
