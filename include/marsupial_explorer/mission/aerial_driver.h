// The simulated drone of the closed-loop mission: it rides on the ground robot (a fixed mount
// offset) until launch() — the handoff was accepted — then climbs to a flight height above the
// floor, follows its way points with speed and acceleration limits, and never enters space
// closer to the rock than its radius + margin (the world's signed distance; a move that would is
// refused and reported, and slides along the rock where that keeps the clearance, as a flight
// controller's collision guard would). After its endurance budget it lands where it is.
// Not thread-safe.
#pragma once

#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/mission/path_tracker.h"
#include "marsupial_explorer/sim/ground_truth.h"
#include "marsupial_explorer/sim/world.h"

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace me {

struct AerialDriverConfig {
  Vec3d mount_xyz_m = Vec3d(-0.25, 0.0, 0.55);  //!< aerial base_link in ground base_link [m]
  double flight_height_m = 1.2;     //!< cruise height of base_link above the floor [m], > 0
  double max_speed_mps = 1.0;       //!< 3D speed limit (0, 10]
  double max_vertical_mps = 0.5;    //!< climb / descent limit, (0, max_speed]
  double max_accel_mps2 = 1.0;      //!< > 0
  double max_yaw_rate_radps = 1.0;  //!< > 0
  double radius_m = 0.25;           //!< body radius (0.5 m rotor tip to tip) [m], > 0
  double clearance_margin_m = 0.1;  //!< kept on top of the radius [m], >= 0
  double endurance_s = 480.0;       //!< flight time from take-off to landing [s], > 0
  double goal_tolerance_m = 0.2;    //!< a way point is reached within this [m], > 0
  double lookahead_m = 0.5;         //!< pure-pursuit carrot along a path [m], > 0
  double landed_height_m = 0.15;    //!< base_link above the floor when landed [m], > 0
  double max_substep_m = 0.05;      //!< translation checked per sub-step [m], > 0
  void validate() const;
};

enum class AerialState { kMounted, kTakingOff, kFlying, kLanding, kLanded };
const char* aerialStateName(AerialState s);

class AerialDriver {
 public:
  /// `world` is kept by reference. Starts mounted on the ground robot at T_W_G.
  AerialDriver(const World& world, const AerialDriverConfig& config, const Transform& T_W_G);

  /// The handoff was accepted: take off (only while mounted; returns false otherwise).
  bool launch();
  /// A way point to fly to (world frame); ignored until airborne. yaw: none = face the motion.
  /// Replaces any path.
  void setWaypoint(const Vec3d& p_W);
  /// A path to follow (world frame), pure pursuit in 3D; an empty path hovers.
  void setPath(const std::vector<Vec3d>& path_W);
  void clearWaypoint() { path_.clear(); }

  /// Advances dt_s [s] (> 0); T_W_G is the ground robot's pose (followed while mounted).
  void step(double dt_s, const Transform& T_W_G);

  /// T_W_A: level attitude, yaw of the motion (or of the ground robot while mounted).
  const Transform& pose() const { return T_W_A_; }
  const Vec3d& velocity() const { return vel_; }  //!< world frame [m/s]
  AerialState state() const { return state_; }
  bool airborne() const {
    return state_ == AerialState::kTakingOff || state_ == AerialState::kFlying;
  }
  double flightTimeS() const { return flight_time_s_; }
  double enduranceLeftS() const { return std::max(0.0, config_.endurance_s - flight_time_s_); }
  double distanceFlownM() const { return distance_m_; }
  double maxSpeedFlownMps() const { return max_speed_; }
  /// The smallest signed distance to the rock at any airborne position reached [m].
  double minClearanceM() const { return min_clearance_m_; }
  /// Moves refused because they would come closer than radius + margin to the rock (a refused
  /// move may still slide along the rock where that keeps the clearance).
  std::size_t refusedSteps() const { return refused_steps_; }
  bool blocked() const { return blocked_; }                //!< the last attempted move was refused
  const std::string& message() const { return message_; }  //!< last event, in words
  const AerialDriverConfig& config() const { return config_; }

 private:
  bool tryMove(const Vec3d& wanted);
  bool allowed(const Vec3d& next, double d_next) const;
  /// The velocity the state wants at p (and its transitions); nullopt when it has just landed.
  std::optional<Vec3d> wantedVelocity(const Vec3d& p);
  /// Moves by delta in checked sub-steps (stops at the first refused one).
  void moveBy(const Vec3d& delta);
  Vec3d slide(const Vec3d& next) const;
  double floorBelow(const Vec3d& p) const;

  const World* world_;
  GroundTruth gt_;
  AerialDriverConfig config_;
  AerialState state_ = AerialState::kMounted;
  Transform T_W_A_ = Transform::Identity();
  Vec3d vel_ = Vec3d::Zero();
  double yaw_ = 0.0;
  PathTracker<3> path_;
  double takeoff_z_ = 0.0;
  double flight_time_s_ = 0.0, distance_m_ = 0.0, max_speed_ = 0.0;
  double min_clearance_m_ = std::numeric_limits<double>::infinity();
  //! the clearance of the pose it was computed at (tryMove's last step), so allowed() does not
  //! compute it again while the drone stays inside the margin
  mutable Vec3d clearance_at_ = Vec3d::Constant(std::numeric_limits<double>::quiet_NaN());
  mutable double clearance_here_m_ = 0.0;
  std::size_t refused_steps_ = 0;
  bool blocked_ = false, sliding_ = false;
  std::string message_ = "mounted";
};

}  // namespace me
