// Dynamic Time Warping distance between 3D paths (paper §III-C: candidate paths are clustered by
// DTW distance). Pure functions, thread-safe.
#pragma once

#include "marsupial_explorer/common/types.h"

#include <vector>

namespace me {

using Path3d = std::vector<Vec3d>;

struct DtwResult {
  double total_m = 0.0;   //!< sum of point distances along the optimal warping path [m]
  std::size_t steps = 0;  //!< length of the warping path (max(n, m) <= steps <= n + m - 1)
  double mean_m() const { return steps ? total_m / static_cast<double>(steps) : 0.0; }
};

/// Classic DTW with Euclidean point cost and steps (1,0), (0,1), (1,1). O(n·m) time, O(m) memory.
/// Both paths empty → 0; exactly one empty → infinite total.
DtwResult dtw(const Path3d& a, const Path3d& b);

/// Resamples a polyline to points `spacing_m` apart along its length (keeps both ends), so DTW
/// compares shapes rather than node densities.
Path3d resamplePath(const Path3d& path, double spacing_m);

}  // namespace me
