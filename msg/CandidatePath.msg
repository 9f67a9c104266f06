# A candidate path Pi through G_C with its confidence Pi_C (paper eq. 8).
uint64[] node_ids
float32 confidence
bool penalized                 # some node had C(n) <= C_crit
