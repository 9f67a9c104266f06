#include "marsupial_explorer/sim/material.h"

namespace me {
namespace {

// name, class, albedo, texture amplitude, texture scale, reflectivity, dropout factor
const std::array<MaterialInfo, kNumMaterials> kMaterials = {{
    {"rock", TerrainClass::kUntraversable, {0.42f, 0.40f, 0.38f}, 0.35f, 0.30f, 0.35f, 1.0f},
    {"asphalt", TerrainClass::kOptimal, {0.22f, 0.22f, 0.24f}, 0.15f, 0.05f, 0.15f, 1.0f},
    {"dirt", TerrainClass::kOptimal, {0.45f, 0.33f, 0.22f}, 0.25f, 0.20f, 0.30f, 1.0f},
    {"gravel", TerrainClass::kRough, {0.55f, 0.53f, 0.50f}, 0.60f, 0.04f, 0.40f, 1.0f},
    {"sand", TerrainClass::kRough, {0.80f, 0.70f, 0.48f}, 0.12f, 0.50f, 0.45f, 1.0f},
    {"water", TerrainClass::kUndesirable, {0.10f, 0.22f, 0.35f}, 0.10f, 1.00f, 0.05f, 8.0f},
    {"ice", TerrainClass::kUndesirable, {0.78f, 0.88f, 0.95f}, 0.08f, 0.80f, 0.20f, 4.0f},
    {"rubble", TerrainClass::kUntraversable, {0.50f, 0.45f, 0.40f}, 0.50f, 0.10f, 0.35f, 1.0f},
    {"concrete", TerrainClass::kUntraversable, {0.62f, 0.62f, 0.60f}, 0.10f, 0.15f, 0.50f, 1.0f},
    {"metal", TerrainClass::kUntraversable, {0.55f, 0.25f, 0.15f}, 0.20f, 0.25f, 0.70f, 2.0f},
}};

}  // namespace

const MaterialInfo& materialInfo(Material m) {
  const auto i = static_cast<std::size_t>(m);
  return kMaterials[i < kMaterials.size() ? i : 0];
}

std::optional<Material> materialFromName(const std::string& name) {
  for (int i = 0; i < kNumMaterials; ++i) {
    if (name == kMaterials[i].name) return static_cast<Material>(i);
  }
  return std::nullopt;
}

std::vector<std::string> materialNames() {
  std::vector<std::string> names;
  for (const auto& m : kMaterials) names.emplace_back(m.name);
  return names;
}

}  // namespace me
