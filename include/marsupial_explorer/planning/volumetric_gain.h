// Volumetric gain Φ(n) of a graph node from the voxel counts in its sensor frustum (paper eq. 5).
// Pure, thread-safe.
#pragma once

#include "marsupial_explorer/common/frustum_counts.h"

namespace me {

struct VolumetricGainConfig {
  double w_unknown = 1.0;   //!< w_u: weight of unknown voxels, >= 0
  double w_free = 0.1;      //!< w_f: weight of free voxels, >= 0 (w_u + w_f > 0)
  double w_occupied = 1.0;  //!< w_o: weight of occupied voxels, > 0
  double phi_min = 0.35;    //!< Φ > phi_min marks a frontier node (docs/planner_tuning.md)
  void validate() const;
};

/// Φ = log((w_u e^û + w_f e^f̂) / (w_o e^ô)) with û, f̂, ô the fractions of unknown, free and
/// occupied voxels (paper eq. 5). An empty frustum gives û = f̂ = ô = 0.
double volumetricGain(const FrustumCounts& counts, const VolumetricGainConfig& config);

inline bool isFrontier(double gain, const VolumetricGainConfig& config) {
  return gain > config.phi_min;
}

}  // namespace me
