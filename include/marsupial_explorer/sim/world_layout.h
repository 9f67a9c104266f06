// The geometry of one procedurally generated world (WorldGenerator's inner step): an approach
// tunnel network the ground robot can drive (bends, junctions, side branches, a chamber, grades,
// patches, narrows, boulders and rubble) and the family's barrier at its end. One layout per
// random stream; not thread-safe (each layout owns its random numbers).
#pragma once

#include "marsupial_explorer/sim/world_spec.h"

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace me {

/// What a generated world is built around.
enum class WorldFamily {
  kDrop,        //!< a tunnel ending at a ledge above a lower cavern whose tunnel goes on
  kPit,         //!< a pit across the tunnel's full width, the tunnel going on beyond it
  kStairsUp,    //!< stairs up to a gallery
  kStairsDown,  //!< stairs down to a lower tunnel
  kShaft,       //!< a dead end with a shaft up to a loft
  kOpen,        //!< no barrier: a drivable network with a loop
  kMixed,       //!< one of the above, chosen by the seed
};
std::string familyName(WorldFamily f);
/// Inverse of familyName ("any" is kMixed); nullopt for an unknown name.
std::optional<WorldFamily> familyFromName(const std::string& name);
std::vector<std::string> familyNames();  //!< every name familyFromName accepts
bool familyHasBarrier(WorldFamily f);

/// Shortest distance between the xy segments ab and cd [m].
double segmentDistance2d(const Vec2d& a, const Vec2d& b, const Vec2d& c, const Vec2d& d);

/// Uniform numbers from std::mt19937 with the arithmetic written out (the standard
/// distributions differ between library versions; this stream does not).
class GenRandom {
 public:
  explicit GenRandom(std::uint32_t seed) : engine_(seed) {}
  double uniform() { return engine_() * (1.0 / 4294967296.0); }  //!< [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int integer(int lo, int hi) {  //!< [lo, hi]
    return lo + static_cast<int>(uniform() * (hi - lo + 1));
  }
  bool chance(double p) { return uniform() < p; }
  double sign() { return chance(0.5) ? 1.0 : -1.0; }

 private:
  std::mt19937 engine_;
};

class WorldLayout {
 public:
  /// A place the family means as a barrier: every deployment-boundary point must lie near one.
  struct Site {
    std::string name;
    Vec3d position = Vec3d::Zero();
  };

  WorldLayout(WorldFamily family, std::uint32_t stream_seed);
  /// The world, or nullopt when this random layout does not fit (pieces too close, too large);
  /// why() says what did not fit.
  std::optional<WorldSpec> build(double max_extent_m);
  const std::vector<Site>& sites() const { return sites_; }
  const std::string& why() const { return why_; }

 private:
  /// A piece's xy footprint for the clearance checks: a capsule around a segment over a z range.
  struct Footprint {
    Vec2d a, b;
    double radius_m;
    double z_lo_m, z_hi_m;
    std::vector<Vec2d> joints;  //!< points where it is meant to touch other pieces
  };
  /// A straight flat stretch of tunnel that can hold one feature.
  struct Slot {
    Vec3d a, b;  //!< usable part of the centreline (away from the vertices) [m]
    double half_width_m;
    double height_m;
  };

  // Approach network (world_layout.cpp).
  bool buildApproach();
  /// A tunnel centreline.
  struct Path {
    std::vector<Vec3d> points;
  };
  Path makePath(const Vec3d& start, double heading_rad, int segments, double min_len_m,
                double max_len_m, double max_turn_rad, double max_grade_rad, double half_width_m);
  /// Adds the tunnel along `path` if it clears every piece it does not join at `joints`.
  bool addTunnel(WorldSpec::Tunnel t, const Path& path, const std::vector<Vec2d>& joints,
                 bool slots);
  bool addBranch(std::size_t vertex);
  bool addLoop();
  void addApproachChamber(std::size_t vertex);
  void addJunction(const Vec3d& at, const std::vector<double>& headings_rad);
  void trimSlots();
  bool placeFeatures();  //!< false when fewer than two straight stretches are left
  void addFeature(int kind, const Slot& s);
  bool clear(const Footprint& f) const;
  void reserve(const Footprint& f) { footprints_.push_back(f); }

  // The family's barrier at the end of the approach (world_barriers.cpp).
  bool addBarrier();
  bool addDrop();
  bool addPit();
  bool addStairsUp();
  bool addStairsDown();
  bool addShaft();
  bool addGoingOn(const std::string& name, const std::vector<Vec3d>& lead, double heading_rad,
                  const std::vector<Vec2d>& joints);
  void checkpoint(const std::string& name, const Vec3d& p, bool reachable);

  WorldFamily family_;
  GenRandom rng_;
  WorldSpec spec_;
  std::vector<Footprint> footprints_;
  std::vector<Slot> slots_;
  std::vector<Site> sites_;
  std::string why_;
  // The approach's main tunnel: vertices, and the shape every tunnel shares.
  std::vector<Vec3d> main_;
  double width_m_ = 4.0, height_m_ = 2.8, roughness_m_ = 0.08;
  Material floor_ = Material::kDirt;
  std::vector<Vec3d> route_;
};

}  // namespace me
