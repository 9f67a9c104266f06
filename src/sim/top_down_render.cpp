#include "marsupial_explorer/sim/top_down_render.h"

#include "marsupial_explorer/common/config_check.h"

#include <algorithm>
#include <cmath>

namespace me {

std::array<std::uint8_t, 3> terrainClassColor(TerrainClass c) {
  switch (c) {
    case TerrainClass::kOptimal:
      return {60, 170, 60};
    case TerrainClass::kRough:
      return {215, 190, 50};
    case TerrainClass::kUndesirable:
      return {60, 110, 220};
    case TerrainClass::kUntraversable:
      return {190, 60, 50};
  }
  return {128, 128, 128};
}

TopDownImage renderTopDown(const World& world, const TopDownConfig& config,
                           const ReachabilityMap* reach) {
  check(config.resolution_m, GT, 0.0, "resolution_m");
  const Aabb& b = world.bounds();
  TopDownImage img;
  img.resolution_m = config.resolution_m;
  img.width = static_cast<int>(std::ceil((b.max.x() - b.min.x()) / config.resolution_m));
  img.height = static_cast<int>(std::ceil((b.max.y() - b.min.y()) / config.resolution_m));
  img.origin_m = Vec2d(b.min.x(), b.max.y());
  img.rgb.assign(3 * static_cast<std::size_t>(img.width) * img.height, 0);
  // Heights of the floors shade from 0.55 (lowest) to 1.0 (highest).
  const double z_lo = b.min.z(), z_span = std::max(1e-6, b.max.z() - b.min.z());
  for (int v = 0; v < img.height; ++v) {
    for (int u = 0; u < img.width; ++u) {
      const double x = img.origin_m.x() + (u + 0.5) * config.resolution_m;
      const double y = img.origin_m.y() - (v + 0.5) * config.resolution_m;
      std::vector<GroundLevel> levels;
      for (const GroundLevel& g : world.groundLevels(x, y)) {
        if (g.clearance_m >= config.min_clearance_m && g.z_m <= config.max_floor_z_m) {
          levels.push_back(g);
        }
      }
      if (levels.empty()) continue;
      const GroundLevel& top = levels.back();
      const auto base = terrainClassColor(top.terrain_class);
      const double height_shade = 0.55 + 0.45 * (top.z_m - z_lo) / z_span;
      // Light from the north-west: slopes facing it are brighter.
      const double hill =
          std::clamp(0.75 + 0.5 * top.normal_W.dot(Vec3d(-0.5, 0.5, 0.7)), 0.3, 1.2);
      double shade = height_shade * hill;
      if (levels.size() > 1 && ((u + v) % 6) < 2) shade *= 0.55;  // hatching: floors below
      std::uint8_t* px = &img.rgb[3 * (static_cast<std::size_t>(v) * img.width + u)];
      for (int c = 0; c < 3; ++c) {
        px[c] = static_cast<std::uint8_t>(std::clamp(base[c] * shade, 0.0, 255.0));
      }
      if (reach) {
        const auto s = reach->stateAt(Vec3d(x, y, top.z_m), 0.05);
        if (s == ReachabilityMap::State::kReachable && ((u / 2 + v / 2) % 2 == 0)) {
          for (int c = 0; c < 3; ++c) px[c] = static_cast<std::uint8_t>(0.6 * px[c] + 0.4 * 255);
        }
      }
    }
  }
  if (reach) {
    for (const Vec3d& p : reach->deployment_boundary_W) {
      const int u = static_cast<int>((p.x() - img.origin_m.x()) / config.resolution_m);
      const int v = static_cast<int>((img.origin_m.y() - p.y()) / config.resolution_m);
      if (u < 0 || v < 0 || u >= img.width || v >= img.height) continue;
      std::uint8_t* px = &img.rgb[3 * (static_cast<std::size_t>(v) * img.width + u)];
      px[0] = 255;
      px[1] = 0;
      px[2] = 255;
    }
  }
  return img;
}

}  // namespace me
