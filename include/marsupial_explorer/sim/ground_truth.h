// Ground-truth terrain queries on a World: floor height and terrain class at (x, y) on the level
// nearest a reference height (multi-level aware), true slope, roughness and step height.
// Immutable; thread-safe.
#pragma once

#include "marsupial_explorer/sim/world.h"

#include <optional>
#include <vector>

namespace me {

class GroundTruth {
 public:
  struct Config {
    double min_clearance_m = 0.3;    //!< a free level lower than this is not a floor [m], > 0
    double window_radius_m = 0.15;   //!< neighbourhood of step height and roughness [m], > 0
    double sample_spacing_m = 0.02;  //!< sample grid inside the window [m], > 0
    double level_search_m = 1.0;     //!< a neighbour level counts if this close in z [m], > 0
    void validate() const;
  };

  explicit GroundTruth(const World& world) : GroundTruth(world, Config()) {}
  GroundTruth(const World& world, const Config& config);

  const World& world() const { return *world_; }
  const Config& config() const { return config_; }

  /// The floors at (x, y) with at least min_clearance_m of free height, bottom up.
  std::vector<GroundLevel> levels(double x_m, double y_m) const;
  /// The floor at (x, y) nearest in height to z_ref_m (e.g. the robot's current floor).
  std::optional<GroundLevel> level(double x_m, double y_m, double z_ref_m) const;
  std::optional<double> groundHeight(double x_m, double y_m, double z_ref_m) const;
  std::optional<TerrainClass> terrainClass(double x_m, double y_m, double z_ref_m) const;
  /// Angle between the floor normal and +z [rad].
  std::optional<double> slopeRad(double x_m, double y_m, double z_ref_m) const;
  /// Largest minus smallest floor height within window_radius_m on the same level [m]
  /// (a neighbour more than level_search_m away in z, e.g. the bottom of a pit, counts too).
  std::optional<double> stepHeightM(double x_m, double y_m, double z_ref_m) const;
  /// Standard deviation of the floor heights about their least-squares plane in the window [m].
  std::optional<double> roughnessM(double x_m, double y_m, double z_ref_m) const;

 private:
  std::vector<Vec3d> windowSamples(double x_m, double y_m, double z_ref_m) const;

  const World* world_;
  Config config_;
};

}  // namespace me
