#include "marsupial_explorer/common/terrain_class.h"

namespace me {

const char* terrainClassName(TerrainClass c) {
  switch (c) {
    case TerrainClass::kUntraversable:
      return "untraversable";
    case TerrainClass::kUndesirable:
      return "undesirable";
    case TerrainClass::kRough:
      return "rough";
    case TerrainClass::kOptimal:
      return "optimal";
  }
  return "unknown";
}

std::optional<TerrainClass> terrainClassFromName(const std::string& name) {
  for (int i = 0; i < kNumTerrainClasses; ++i) {
    const auto c = static_cast<TerrainClass>(i);
    if (name == terrainClassName(c)) return c;
  }
  return std::nullopt;
}

}  // namespace me
