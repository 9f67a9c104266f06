// A top-down picture of a World: the highest floor of each column coloured by terrain class and
// shaded by height and slope, rock in black, multi-level columns hatched, optionally the ground
// robot's reachable set and deployment boundary. Pure; thread-safe.
#pragma once

#include "marsupial_explorer/sim/reachability.h"
#include "marsupial_explorer/sim/world.h"

#include <array>
#include <cstdint>
#include <vector>

namespace me {

struct TopDownImage {
  int width = 0, height = 0;
  double resolution_m = 0.1;
  Vec2d origin_m = Vec2d::Zero();  //!< world (x, y) of the top-left pixel's top-left corner
  std::vector<std::uint8_t> rgb;   //!< 3 · width · height, row 0 = largest y
};

struct TopDownConfig {
  double resolution_m = 0.1;     //!< pixel edge [m], > 0
  double max_floor_z_m = 1e9;    //!< ignore floors above this (e.g. hide a loft) [m]
  double min_clearance_m = 0.3;  //!< floors lower than this are not drawn [m]
};

/// Renders the world; `reach` (may be null) outlines reachable floors and the boundary.
TopDownImage renderTopDown(const World& world, const TopDownConfig& config,
                           const ReachabilityMap* reach = nullptr);

/// Colour of a terrain class in pictures: optimal green, rough yellow, undesirable blue,
/// untraversable red.
std::array<std::uint8_t, 3> terrainClassColor(TerrainClass c);

}  // namespace me
