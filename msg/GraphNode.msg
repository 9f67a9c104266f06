# One vertex of a navigation graph (paper §III-C).
uint64 id
geometry_msgs/Point position   # in the graph's header.frame_id [m]
float64 yaw                    # heading [rad]
float32 volumetric_gain        # Phi(n), paper eq. 6, in [0, 1]
float32 trav_geometric         # T^g_avg of the footprint, NaN = unknown
float32 trav_semantic          # T^s_avg of the footprint, NaN = unknown
float32 confidence             # C(n), paper eq. 7, NaN = not evaluated
bool is_frontier               # Phi(n) > Phi_min
