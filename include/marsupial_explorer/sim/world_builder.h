// Composite world features (tunnels with rough walls, stairs) built from primitives, and the
// deterministic random numbers they use. Not thread-safe (one builder per world).
#pragma once

#include "marsupial_explorer/sim/world.h"

#include <cstdint>
#include <string>
#include <vector>

namespace me {

/// SplitMix64: a tiny, portable, seedable generator (same numbers on every platform).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box-Muller, one value per call).
  double normal();
  /// Approximately standard normal and cheap: the centred sum of four 16-bit uniforms
  /// (Irwin-Hall, n = 4, scaled to unit variance; |value| < 3.47).
  double approxNormal() {
    const std::uint64_t r = next();
    const double sum = static_cast<double>((r & 0xFFFF) + ((r >> 16) & 0xFFFF) +
                                           ((r >> 32) & 0xFFFF) + (r >> 48)) *
                       (1.0 / 65536.0);
    return (sum - 2.0) * 1.7320508075688772;
  }

 private:
  std::uint64_t state_;
};

/// A tunnel along a polyline of floor centre points.
struct TunnelSpec {
  std::string name;
  std::vector<Vec3d> points;      //!< floor centreline [m]
  double width_m = 4.0;           //!< wall to wall [m]
  double height_m = 3.0;          //!< floor to ceiling [m]
  double wall_roughness_m = 0.0;  //!< largest protrusion of the wall blocks [m]
  Material floor = Material::kDirt;
  Material walls = Material::kRock;
};

/// A straight flight of stairs rising along yaw from `start` (centre of the first riser's foot).
struct StairsSpec {
  Vec3d start = Vec3d::Zero();
  double yaw_rad = 0.0;
  double rise_m = 0.18;
  double run_m = 0.28;
  int count = 10;
  double width_m = 2.0;
  double landing_m = 0.0;  //!< extra length of the top step [m]
  Material material = Material::kConcrete;
};

class WorldBuilder {
 public:
  explicit WorldBuilder(World* world) : world_(world), rng_(1) {}
  void setSeed(std::uint64_t seed) { rng_ = SplitMix64(seed * 0x2545F4914F6CDD1Dull + 17); }
  World& world() { return *world_; }

  /// Rough walls of all tunnels together may have at most this many blocks (a block is 0.3-1 m
  /// long, a gap 0.1-0.8 m, on both walls: about 10 km of rough tunnel), so an absurd tunnel is
  /// refused before it allocates without bound.
  static constexpr std::size_t kMaxWallBlocks = 20000;

  /// One oriented box per segment, a cylinder at every vertex (rounded joints and dead ends) and,
  /// with roughness, blocks protruding from the walls. Throws std::invalid_argument when the
  /// walls would need more than kMaxWallBlocks blocks.
  void addTunnel(const TunnelSpec& t) { addTunnels({t}); }
  /// The tunnels of a world, together: a vertex's joint cylinder is lifted to the floor of the
  /// steepest segment that starts or ends at that point, in any of the tunnels (a flat tunnel
  /// meeting a sloped one at a vertex would otherwise carve the slope's floor down to its own
  /// and leave a step of half its width times the grade at the edge of its disc).
  void addTunnels(const std::vector<TunnelSpec>& tunnels);
  /// One solid box per step.
  void addStairs(const StairsSpec& s);
  /// Adds the tunnels' roughness blocks once every free volume is carved: a block whose wall is
  /// open behind it (a tunnel's mouth inside a junction, a crossing tunnel or chamber) would
  /// stand free in that space, so it is left out. Returns the number left out.
  std::size_t finishWallBlocks();

 private:
  void addWallBlocks(const TunnelSpec& t, const Vec3d& a, const Vec3d& b);

  struct WallBlock {
    Primitive box;
    Material material;
    Vec3d behind_W;  //!< a point just behind the wall the block stands against
  };

  World* world_;
  SplitMix64 rng_;
  std::vector<WallBlock> wall_blocks_;
};

}  // namespace me
