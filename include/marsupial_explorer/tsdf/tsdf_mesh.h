// Marching-cubes mesh of the TSDF zero crossing, vertices coloured by fused traversability, for
// rviz. Pure function of the layer, thread-safe for readers.
#pragma once

#include "marsupial_explorer/common/colormap.h"
#include "marsupial_explorer/tsdf/layer.h"

#include <vector>

namespace me {

struct TsdfMesh {
  std::vector<Vec3f> vertices;        //!< triangle list: 3 consecutive vertices per triangle [m]
  std::vector<float> traversability;  //!< per vertex, NaN when none
  std::vector<Rgb> colors;            //!< traversabilityColor per vertex
  std::size_t triangleCount() const { return vertices.size() / 3; }
};

/// Cubes between voxel centres whose 8 corners are observed (weight >= min_weight) and whose
/// distances change sign.
TsdfMesh extractMesh(const Layer& layer, float min_weight);

}  // namespace me
