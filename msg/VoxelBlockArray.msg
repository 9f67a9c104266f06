# TSDF synchronisation between nodes and robots: changed blocks, or the whole map.
std_msgs/Header header
float32 voxel_size_m
uint32 voxels_per_side
VoxelBlock[] blocks
bool full_map                  # true: the receiver replaces its map with these blocks
