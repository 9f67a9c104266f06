// Whether the ground robot can physically stand at a point of a simulated world, from the ground
// truth: the Husky footprint's reachability from the mission start (Reachability: footprint disc,
// clearance, slope, step between cells, untraversable class) and, when it cannot, the reason in
// words from the world's floors (which limit is broken, by how much, where). Immutable after
// construction; thread-safe.
#pragma once

#include "marsupial_explorer/sim/ground_truth.h"
#include "marsupial_explorer/sim/reachability.h"
#include "marsupial_explorer/sim/robot_model.h"
#include "marsupial_explorer/sim/world.h"

#include <string>

namespace me {

class TraversalCheck {
 public:
  /// Computes the reachability of `robot` from start_W (on the floor) in `world` (kept by
  /// reference). Throws std::invalid_argument when the start itself is not drivable.
  TraversalCheck(const World& world, const RobotModel& robot, const Vec3d& start_W,
                 double resolution_m = 0.1);

  /// True when the footprint centred at (x, y) on the floor within level_tolerance_m() of z_ref_m
  /// is reachable. Otherwise *why (if given) names the reason.
  bool allowed(double x_m, double y_m, double z_ref_m, std::string* why = nullptr) const;
  /// The reason (x, y) near z_ref is not drivable: the first broken limit under the footprint,
  /// nearest cell first. `drop_m` (if given): how far the floor falls there when that limit is a
  /// drop under the footprint or a step down to a neighbouring cell, else 0 [m].
  std::string explain(double x_m, double y_m, double z_ref_m, double* drop_m = nullptr) const;
  /// The drop that refuses a footprint at (x, y): explain()'s drop_m [m] (0: another limit).
  double refusingDrop(double x_m, double y_m, double z_ref_m) const;

  const ReachabilityMap& reachability() const { return reach_; }
  const Reachability::Config& config() const { return config_; }
  const GroundTruth& groundTruth() const { return gt_; }
  const RobotModel& robot() const { return robot_; }
  /// A floor counts as the robot's own if within this height of its current floor [m].
  double levelToleranceM() const { return config_.max_step_m + 0.05; }

 private:
  const World* world_;
  GroundTruth gt_;
  RobotModel robot_;
  Reachability::Config config_;
  ReachabilityMap reach_;
};

}  // namespace me
