// Ground-truth reachability: the floors a ground robot of a given footprint, max slope and max step
// can drive to from a start pose (a flood fill over a multi-level grid), and the "deployment
// needed here" boundary where it must stop although free space continues. Immutable result;
// compute() is thread-safe.
#pragma once

#include "marsupial_explorer/common/polygon_raster.h"
#include "marsupial_explorer/sim/world.h"

#include <cstdint>
#include <vector>

namespace me {

/// The 8-neighbourhood of a grid cell, in the order the footprint's direction bits use.
constexpr int kNeighbourDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kNeighbourDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};

/// One cell of the footprint disc: its offset from the centre cell, its distance [m], and the
/// neighbour directions (bit d: kNeighbourDx/Dy[d]) that stay under the footprint: a step between
/// the cell and such a neighbour lies under the robot; one towards any other lies outside it.
struct FootprintCell {
  Vec2i offset = Vec2i::Zero();
  double distance_m = 0.0;
  std::uint8_t inner_directions = 0;
};

/// The cells of a disc of radius_m on a grid of resolution_m, nearest the centre first.
std::vector<FootprintCell> footprintDisc(double radius_m, double resolution_m);

/// The result: per grid cell up to kMaxLevels floors, each reachable or not.
class ReachabilityMap {
 public:
  static constexpr int kMaxLevels = 4;
  enum class State : std::uint8_t {
    kNone = 0,       //!< no floor
    kBlocked = 1,    //!< floor the robot cannot stand on (slope, step, wall, class, clearance)
    kUnreached = 2,  //!< the robot could stand here but cannot get here from the start
    kReachable = 3,  //!< reachable by the ground robot
  };

  GridGeometry grid;
  std::vector<float> level_z;  //!< size_x · size_y · kMaxLevels, NaN for no floor [m]
  std::vector<State> state;    //!< same indexing
  //! Reachable floor points from which the ground robot's shortest way into free space lying
  //! deeper than deployment_depth_m beyond its reach starts: where an aerial deployment is needed.
  std::vector<Vec3d> deployment_boundary_W;
  bool start_valid = false;  //!< the start pose was drivable

  /// State of the floor at (x, y) nearest z_ref (within tolerance_m), kNone outside the map.
  State stateAt(const Vec3d& p_W, double tolerance_m = 0.5) const;
  bool isReachable(const Vec3d& p_W, double tolerance_m = 0.5) const {
    return stateAt(p_W, tolerance_m) == State::kReachable;
  }
  std::size_t count(State s) const;
  /// Index of the floor of cell (ix, iy) nearest z within tolerance_m, or -1.
  int nearestLevel(int ix, int iy, double z_m, double tolerance_m) const;
  std::size_t index(int ix, int iy, int level) const {
    return (static_cast<std::size_t>(iy) * grid.size_x + ix) * kMaxLevels + level;
  }
};

class Reachability {
 public:
  struct Config {
    double resolution_m = 0.1;          //!< grid cell [m], > 0
    double footprint_radius_m = 0.385;  //!< disc that must be drivable (Husky half width + 5 cm)
    double robot_height_m = 0.39;       //!< clearance needed above the floor [m]
    double max_slope_rad = 0.436;       //!< 25° [rad]
    double max_step_m = 0.10;           //!< largest step between neighbouring cells [m]
    bool avoid_untraversable_class = true;  //!< floors of class untraversable are blocked
    double deployment_depth_m = 1.0;  //!< free space this far beyond the reach needs a flyer [m]
    double aerial_clearance_m = 0.6;  //!< free height the aerial robot needs (0.5 m + margin)
    void validate() const;
  };

  explicit Reachability(const Config& config);
  const Config& config() const { return config_; }

  /// Flood fill from the floor nearest start_W. An undrivable start gives start_valid = false and
  /// nothing reachable.
  ReachabilityMap compute(const World& world, const Vec3d& start_W) const;

 private:
  struct Floors;
  /// 1. The floors of every column, and whether the robot may stand on each.
  void floors(const World& world, ReachabilityMap* m, Floors* f) const;
  /// 2. Hazards: the directions in which a floor's neighbour has none within max_step.
  void hazards(const ReachabilityMap& m, Floors* f) const;
  /// 3. Standable floors: the footprint disc on safe floor, no step or wall inside it.
  void standable(ReachabilityMap* m, const Floors& f) const;
  /// 4. The flood fill from the start over standable floors.
  void floodFill(ReachabilityMap* m, const Vec3d& start_W) const;
  /// 5. The deployment boundary (reachable floors a flyer's shortest way beyond starts from).
  void deploymentBoundary(ReachabilityMap* m, const Floors& f) const;
  Config config_;
};

}  // namespace me
