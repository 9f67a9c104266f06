# A navigation graph at one level of the hierarchy (paper §III-C, §IV-B).
uint8 LOCAL=0                  # G_L, sampled in the local map
uint8 PATHWAYS=1               # G_PW, nodes of the shortest paths to frontiers
uint8 CANDIDATE=2              # G_C, one candidate path per cluster
uint8 UNIFIED=3                # candidate path to the barrier + global frontiers (handoff)
uint8 GLOBAL=4                 # unexplored frontiers kept for later
std_msgs/Header header
uint8 level
GraphNode[] nodes
GraphEdge[] edges
