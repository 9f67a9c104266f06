// Groups candidate paths that follow the same route by their DTW distance and keeps one
// representative per group (paper §III-C: G_PW paths → clusters → G_C). Pure, thread-safe.
#pragma once

#include "marsupial_explorer/planning/dtw.h"

#include <cstddef>
#include <vector>

namespace me {

struct PathClusteringConfig {
  double dtw_threshold_m = 1.0;     //!< mean DTW distance [m] below which two paths are one route
  double resample_spacing_m = 0.5;  //!< paths are resampled to this spacing before DTW [m]
  void validate() const;
};

struct PathCluster {
  std::size_t representative = 0;    //!< index of the best-scoring member
  std::vector<std::size_t> members;  //!< indices into the input, representative first
};

/// Leader clustering in descending score order (ties: lower index first): a path joins the first
/// cluster whose representative lies within the threshold, else it founds a new cluster.
/// Deterministic; O(paths · clusters · DTW). `scores` must have one entry per path.
std::vector<PathCluster> clusterPaths(const std::vector<Path3d>& paths,
                                      const std::vector<double>& scores,
                                      const PathClusteringConfig& config);

}  // namespace me
