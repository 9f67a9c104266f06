// Notices a robot that is commanded along a path but does not move: it pushes against something
// the map does not show (a rock below the body capsule, a ledge the elevation map smoothed) or
// that the planner's body model passes by a hair. After `timeout_s` without `min_progress_m` of
// travel or `min_turn_rad` of turning, it names a keep-out (keep_out.h) on the commanded path
// just ahead of the robot, so the next plans go around the place instead of into it again. A
// robot that is told to stand (no path, or a path shorter than min_path_m) is never stalled.
// Not thread-safe.
#pragma once

#include "marsupial_explorer/planning/keep_out.h"
#include "marsupial_explorer/planning/map_interfaces.h"

#include <optional>
#include <vector>

namespace me {

struct StallMonitorConfig {
  double timeout_s = 6.0;              //!< stalled after this long without progress [s]; 0 = off
  double min_progress_m = 0.15;        //!< travel that counts as progress [m], > 0
  double min_turn_rad = 0.35;          //!< turning that counts as progress [rad], > 0
  double min_path_m = 0.5;             //!< shorter commanded paths are "stand here" [m], > 0
  double keepout_ahead_m = 0.5;        //!< keep-out centre this far along the path [m], > 0
  double keepout_radius_m = 0.3;       //!< [m], > 0
  double keepout_half_height_m = 1.0;  //!< [m], > 0
  void validate() const;
};

class StallMonitor {
 public:
  explicit StallMonitor(const StallMonitorConfig& config);

  /// One planning cycle at time t_s [s] (non-decreasing): the robot's pose and the path it is
  /// being sent along (empty: told to stand). Returns the keep-out when the robot has stalled;
  /// the clock restarts then, so a robot still stuck yields the next keep-out a timeout later.
  std::optional<KeepOut> update(double t_s, const PlanarPose& robot,
                                const std::vector<Vec3d>& commanded_path);
  std::size_t stalls() const { return stalls_; }
  const StallMonitorConfig& config() const { return config_; }

 private:
  void restart(double t_s, const PlanarPose& robot);

  StallMonitorConfig config_;
  std::optional<double> since_s_;  //!< commanded and not progressing since
  PlanarPose reference_;           //!< the pose at since_s_
  std::size_t stalls_ = 0;
};

}  // namespace me
