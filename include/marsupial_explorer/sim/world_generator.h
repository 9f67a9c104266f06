// Procedural world generator: from a seed and a family, a world file in the format of
// docs/worlds.md whose ground truth (Reachability of the Husky from the start) agrees with what
// the family means: a barrier family has its deployment boundary at the barrier and aerial space
// beyond it, an open world has no deployment boundary, and every checkpoint's ground_reachable is
// true. Deterministic: the same seed and family give the same bytes. Thread-safe (const).
#pragma once

#include "marsupial_explorer/sim/reachability.h"
#include "marsupial_explorer/sim/world.h"
#include "marsupial_explorer/sim/world_layout.h"

#include <cstdint>
#include <string>
#include <vector>

namespace me {

/// A world's ground truth, as the generator checks it and the world_gen tool prints it.
struct GeneratedWorldInfo {
  /// A cluster of deployment-boundary points (linked within the deployment depth, 1 m).
  struct Barrier {
    Vec3d centroid_W = Vec3d::Zero();  //!< [m]
    std::size_t points = 0;
    //! A region beyond the reach of at least min_region_m3 starts within the deployment depth
    //! (+ two volume cells) of it: a true barrier, not the top of a boulder.
    bool leads_beyond = false;
  };
  std::string name;
  std::string family;  //!< the concrete family (never "mixed")
  std::uint32_t seed = 0;
  int attempt = 0;  //!< layouts rejected before this one
  bool start_valid = false;
  bool has_barrier = false;         //!< some Barrier leads beyond
  std::size_t boundary_points = 0;  //!< ReachabilityMap::deployment_boundary_W.size()
  std::vector<Barrier> barriers;
  //! Free volume of the regions beyond the reach (each >= min_region_m3) the aerial robot can
  //! reach from the ground robot's floors [m³].
  double beyond_volume_m3 = 0.0;
  std::size_t checkpoints = 0, checkpoints_agreeing = 0;
};

/// The info as a small YAML document (the world_gen tool's --info file).
std::string toYaml(const GeneratedWorldInfo& info);

/// Settings of WorldGenerator (outside the class so it can be a default argument).
struct WorldGeneratorConfig {
  int max_attempts = 40;                   //!< layouts tried per seed before giving up, >= 1
  double max_extent_m = 60.0;              //!< largest side of the world's xy footprint [m], > 0
  double reachability_resolution_m = 0.1;  //!< ground-truth grid [m], > 0
  double volume_cell_m = 0.25;             //!< column grid of the beyond-barrier volume [m], > 0
  //! Smaller regions beyond the reach (a boulder's top) are not barriers [m³], >= 0.
  double min_region_m3 = 2.0;
  //! A barrier family needs at least this much aerial space beyond its barrier [m³], >= 0
  //! (the world bench's targets count barriers with 50 m³ beyond: docs/world_bench.md).
  double min_beyond_m3 = 50.0;
  //! Every deployment-boundary point lies within this of the family's barrier [m], > 0.
  double barrier_tolerance_m = 3.0;
  void validate() const;
};

class WorldGenerator {
 public:
  using Config = WorldGeneratorConfig;
  struct Result {
    std::string yaml;
    GeneratedWorldInfo info;
  };

  explicit WorldGenerator(const Config& config = Config());
  const Config& config() const { return config_; }

  /// The world of `seed` in `family` (kMixed: a family chosen by the seed). Throws
  /// std::runtime_error when no layout of max_attempts agrees with its ground truth. `rejected`
  /// (optional) receives why each rejected layout was rejected.
  Result generate(std::uint32_t seed, WorldFamily family,
                  std::vector<std::string>* rejected = nullptr) const;

  /// The ground truth of a loaded world (Reachability of the Husky from its start).
  GeneratedWorldInfo analyze(const World& world) const;
  /// The same from a reachability map already computed for `world`.
  GeneratedWorldInfo analyze(const World& world, const ReachabilityMap& reach) const;

  /// The family kMixed stands for at `seed`.
  static WorldFamily concreteFamily(std::uint32_t seed, WorldFamily family);

 private:
  /// Why a layout's ground truth disagrees with its family ("" when it agrees).
  std::string disagreement(const GeneratedWorldInfo& info, const World& world,
                           const ReachabilityMap& reach, WorldFamily family,
                           const std::vector<WorldLayout::Site>& sites) const;

  Config config_;
};

}  // namespace me
