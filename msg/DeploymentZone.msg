# Where the ground robot's confident driving ends and the aerial robot should take over.
std_msgs/Header header
uint64 id
geometry_msgs/Pose pose        # barrier location in header.frame_id
float32 path_confidence        # Pi_C of the penalized path leading here
uint64[] frontier_ids          # frontier nodes beyond the barrier
string reason                  # human-readable cause (e.g. "step 0.32 m > h_crit")
