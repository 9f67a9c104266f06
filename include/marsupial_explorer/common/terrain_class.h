// The four semantic traversability levels of the paper (§III-B) and their wire encoding, shared by
// the simulator's ground truth, the segmenters and the point clouds they label. Pure, thread-safe.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace me {

/// Label values used in images and PointCloud2 `label` fields.
enum class TerrainClass : std::uint8_t {
  kUntraversable = 0,  //!< walls, rubble, drop-offs: a ground robot cannot drive here
  kUndesirable = 1,    //!< water, ice
  kRough = 2,          //!< gravel, sand
  kOptimal = 3,        //!< asphalt, dirt
};
constexpr std::uint8_t kNoTerrainClass = 255;  //!< "no semantic value" in a label field
constexpr int kNumTerrainClasses = 4;

/// "untraversable", "undesirable", "rough", "optimal".
const char* terrainClassName(TerrainClass c);
/// Inverse of terrainClassName; nullopt for any other string.
std::optional<TerrainClass> terrainClassFromName(const std::string& name);

}  // namespace me
