// Surface materials of the synthetic worlds: their terrain class (paper §III-B), camera appearance
// and LiDAR reflectivity. A fixed table; pure, thread-safe.
#pragma once

#include "marsupial_explorer/common/terrain_class.h"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace me {

/// Every material a world may use. The order is part of the ground-truth wire format (the
/// `material` image values), so append only.
enum class Material : std::uint8_t {
  kRock = 0,      //!< tunnel walls and ceilings
  kAsphalt = 1,   //!< optimal
  kDirt = 2,      //!< optimal
  kGravel = 3,    //!< rough
  kSand = 4,      //!< rough
  kWater = 5,     //!< undesirable
  kIce = 6,       //!< undesirable
  kRubble = 7,    //!< boxes and boulders: untraversable
  kConcrete = 8,  //!< stairs: untraversable for a ground robot
  kMetal = 9,     //!< pipes, machinery: untraversable
};
constexpr int kNumMaterials = 10;

/// How a material looks and what it means.
struct MaterialInfo {
  const char* name;
  TerrainClass terrain_class;
  std::array<float, 3> albedo_rgb;  //!< base colour, each in [0, 1]
  float texture_amplitude;          //!< relative brightness variation of the texture, [0, 1]
  float texture_scale_m;            //!< feature size of the texture [m]
  float reflectivity;               //!< LiDAR reflectivity in [0, 1]
  float dropout_factor;             //!< multiplies the LiDAR dropout probability (specular: > 1)
};

/// The table entry of a material.
const MaterialInfo& materialInfo(Material m);
/// The terrain class a material has as a ground surface.
inline TerrainClass terrainClassOf(Material m) { return materialInfo(m).terrain_class; }
/// "rock", "asphalt", ...
inline const char* materialName(Material m) { return materialInfo(m).name; }
/// Inverse of materialName; nullopt for an unknown name.
std::optional<Material> materialFromName(const std::string& name);
/// All material names, in enum order (for error messages and docs).
std::vector<std::string> materialNames();

}  // namespace me
