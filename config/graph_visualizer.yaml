# graph_visualizer_node parameters (all optional; these are the defaults).
node_scale_m: 0.25        # sphere diameter of ordinary graph nodes [m]; about a third of a Husky width
frontier_scale_m: 0.6     # frontiers drawn larger so they stand out beside the robot [m]
edge_width_m: 0.04        # edge line width [m]
marker_lifetime_s: 0.0    # 0: markers stay until the next graph replaces them [s]
