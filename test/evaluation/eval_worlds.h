// Worlds and fixtures shared by the evaluation tests.
#pragma once

#include "marsupial_explorer/evaluation/free_space_grid.h"
#include "marsupial_explorer/sim/reachability.h"
#include "marsupial_explorer/sim/robot_model.h"
#include "marsupial_explorer/sim/world.h"

#include <memory>
#include <string>

namespace me::test {

/// A 10 × 6 × 3 m hall with a 1 × 1 m pillar from floor to ceiling at (5, 0): 177 m³ free.
inline World hallWithPillar() {
  return World::fromYamlString(R"(
name: hall
start: {position: [2.0, 0.0, 0.0]}
chambers:
  - {name: hall, min: [0.0, -3.0, 0.0], max: [10.0, 3.0, 3.0]}
rubble:
  - {shape: box, center: [5.0, 0.0, 1.5], size: [1.0, 1.0, 3.0]}
)");
}

/// stairs_gallery with the Husky's reachability from its start, built once per test binary.
struct StairsGallery {
  World world;
  ReachabilityMap reach;
  std::unique_ptr<FreeSpaceGrid> grid;  //!< default config (0.25 m voxels)
  static const StairsGallery& get() {
    static const std::unique_ptr<StairsGallery> instance = [] {
      auto s = std::make_unique<StairsGallery>();
      s->world =
          World::fromYamlFile(std::string(ME_SOURCE_DIR) + "/config/worlds/stairs_gallery.yaml");
      s->reach = Reachability(RobotModel::husky().reachabilityConfig())
                     .compute(s->world, s->world.info().start_W);
      s->grid = std::make_unique<FreeSpaceGrid>(s->world, s->reach, FreeSpaceGrid::Config());
      return s;
    }();
    return *instance;
  }
};

}  // namespace me::test
