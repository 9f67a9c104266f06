// The simulated Husky of the closed-loop mission: unicycle kinematics with speed and acceleration
// limits following a way point or a path (pure pursuit; the carrot comes nearer at a bend so the
// bend is driven as planned), on the true floor (height, pitch and roll
// from the world), and a physical gate: before every sub-step the next footprint is checked
// against the ground truth (TraversalCheck); a move it cannot make is refused, the robot stops and
// reports "stuck" with the reason, so a planner that chose wrong is visible. Not thread-safe.
#pragma once

#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/mission/path_tracker.h"
#include "marsupial_explorer/mission/traversal_check.h"

#include <string>
#include <vector>

namespace me {

struct GroundDriverConfig {
  double max_linear_mps = 1.0;            //!< (0, 5]
  double max_angular_radps = 1.5;         //!< (0, 10]
  double max_linear_accel_mps2 = 1.0;     //!< > 0
  double max_angular_accel_radps2 = 3.0;  //!< > 0
  double lookahead_m = 0.8;               //!< pure-pursuit carrot along a path, > 0
  //! The carrot comes nearer where the path between it and the robot would stray further than
  //! this from the robot's straight line to it: bends are driven as planned, not cut [m], > 0.
  double max_path_deviation_m = 0.1;
  double goal_tolerance_m = 0.3;   //!< arrived within this distance (xy) [m], > 0
  double turn_in_place_rad = 0.7;  //!< larger heading errors turn on the spot, (0, pi]
  double heading_gain = 2.0;       //!< angular speed per rad of heading error [1/s], > 0
  double max_substep_m = 0.05;     //!< translation checked per sub-step [m], > 0
  //! a move refused because the floor under the footprint (or a step to a neighbouring cell) falls
  //! by more than this is a fall (a real robot would go over the edge), not merely stuck [m], > 0
  double fall_drop_m = 0.3;
  void validate() const;
};

enum class DriveState { kIdle, kDriving, kArrived };
const char* driveStateName(DriveState s);

class GroundDriver {
 public:
  /// Starts at T_W_B_start's (x, y, yaw) on the floor nearest its z. `check` is kept by reference.
  GroundDriver(const TraversalCheck& check, const GroundDriverConfig& config, const Vec3d& start_W,
               double start_yaw_rad);

  /// Drive to one point (xy; z picks nothing, the floor decides). Replaces any path.
  void setGoal(const Vec3d& goal_W);
  /// Follow a path (world frame); an empty path stops the robot (idle).
  void setPath(const std::vector<Vec3d>& path_W);
  /// Stop (decelerating) and forget the goal.
  void clearGoal();

  /// Advances by dt_s [s] (> 0).
  void step(double dt_s);

  /// T_W_B: base_link on the floor, yaw from the kinematics, pitch / roll from the floor.
  const Transform& pose() const { return T_W_B_; }
  double yaw() const { return yaw_; }
  double linearSpeed() const { return v_; }   //!< body x [m/s]
  double angularSpeed() const { return w_; }  //!< about body z [rad/s]
  DriveState state() const { return state_; }
  /// True from a refused move until the robot has moved 0.25 m away; stuckReason() says why.
  bool stuck() const { return stuck_; }
  const std::string& stuckReason() const { return stuck_reason_; }
  std::size_t stuckEvents() const { return stuck_events_; }
  /// True from a refused move over a drop (fall_drop_m) until the robot has moved 0.25 m away;
  /// such a move is a fall, not a stuck event. fallReason() says where and how deep.
  bool fallen() const { return fallen_; }
  const std::string& fallReason() const { return fall_reason_; }
  std::size_t fallEvents() const { return fall_events_; }
  std::size_t refusedSteps() const { return refused_steps_; }
  double distanceDrivenM() const { return distance_m_; }
  const GroundDriverConfig& config() const { return config_; }

 private:
  void updatePose();
  double passedRadius() const;

  const TraversalCheck* check_;
  GroundDriverConfig config_;
  Vec2d xy_;
  double z_ = 0.0, yaw_ = 0.0, v_ = 0.0, w_ = 0.0;
  Transform T_W_B_ = Transform::Identity();
  PathTracker<2> path_;  //!< empty: no goal
  DriveState state_ = DriveState::kIdle;
  bool stuck_ = false;
  Vec2d stuck_xy_ = Vec2d::Zero();
  std::string stuck_reason_;
  std::size_t stuck_events_ = 0, refused_steps_ = 0;
  bool fallen_ = false;
  std::string fall_reason_;
  std::size_t fall_events_ = 0;
  double distance_m_ = 0.0;
};

}  // namespace me
