# One TSDF block: its integer block index and its packed voxel data (format set by the TSDF module).
int32 index_x
int32 index_y
int32 index_z
uint8[] data
