# One record per handoff (paper §IV-B): the aerial graph_handoff_node writes one per HandoffGraph
# call it answers, the ground graph_planner_node one per handoff it sends, once answered or given
# up. Bag-friendly, because "the graph, not the map" is a claim to measure.
uint8 ACCEPTED=0
uint8 REFUSED=1
uint8 REPEATED=2                # the same id again: the first answer returned, not applied again
uint8 GAVE_UP=3                 # ground side: the service stayed unreachable
std_msgs/Header header          # the record's time; frame_id = the graph's frame (map)
string side                     # "aerial" (graph_handoff_node) or "ground" (graph_planner_node)
uint64 id                       # the handoff id
uint8 outcome                   # ACCEPTED, REFUSED, REPEATED or GAVE_UP
string reason                   # the answer's message: why refused or given up, what was applied
uint32 node_count               # nodes of the unified graph
uint32 edge_count               # its edges
uint32 frontier_count           # its frontier nodes
uint32 frontiers_accepted       # frontiers the aerial side took (0 unless accepted)
uint32 attempts                 # ground side: calls made, retries included; aerial side: 0
uint64 payload_bytes            # the serialized HandoffGraph request (what crossed the link)
uint64 map_bytes                # the ground robot's full TSDF map at that moment: its voxel data,
                                # blocks x N^3 x 16 B (the ground side's mirror); 0 = not known
float64 payload_to_map_ratio    # payload_bytes / map_bytes; NaN when map_bytes is 0
