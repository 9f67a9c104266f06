# The candidate paths of one planning cycle (one per DTW cluster), best first; node ids refer to
# the candidate_graph published in the same cycle (same header stamp).
std_msgs/Header header
marsupial_explorer/CandidatePath[] paths
