# An undirected edge between two GraphNode ids.
uint64 from_id
uint64 to_id
float32 length_m               # Euclidean length [m]
