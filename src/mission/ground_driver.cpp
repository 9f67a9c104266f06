#include "marsupial_explorer/mission/ground_driver.h"

#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/transform.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace me {
namespace {

//! A stuck robot counts as free again once this far from where it was stopped [m].
constexpr double kUnstuckDistanceM = 0.25;

//! A path vertex counts as passed within this many max_path_deviation_m of the robot.
constexpr double kPassedVertexDeviations = 2.0;

}  // namespace

void GroundDriverConfig::validate() const {
  check(max_linear_mps, GT, 0.0, "max_linear_mps");
  check(max_linear_mps, LE, 5.0, "max_linear_mps");
  check(max_angular_radps, GT, 0.0, "max_angular_radps");
  check(max_angular_radps, LE, 10.0, "max_angular_radps");
  check(max_linear_accel_mps2, GT, 0.0, "max_linear_accel_mps2");
  check(max_angular_accel_radps2, GT, 0.0, "max_angular_accel_radps2");
  check(lookahead_m, GT, 0.0, "lookahead_m");
  check(max_path_deviation_m, GT, 0.0, "max_path_deviation_m");
  check(goal_tolerance_m, GT, 0.0, "goal_tolerance_m");
  check(turn_in_place_rad, GT, 0.0, "turn_in_place_rad");
  check(turn_in_place_rad, LE, M_PI, "turn_in_place_rad");
  check(heading_gain, GT, 0.0, "heading_gain");
  check(max_substep_m, GT, 0.0, "max_substep_m");
  check(fall_drop_m, GT, 0.0, "fall_drop_m");
}

const char* driveStateName(DriveState s) {
  switch (s) {
    case DriveState::kIdle:
      return "idle";
    case DriveState::kDriving:
      return "driving";
    case DriveState::kArrived:
      return "arrived";
  }
  return "?";
}

GroundDriver::GroundDriver(const TraversalCheck& check, const GroundDriverConfig& config,
                           const Vec3d& start_W, double start_yaw_rad)
    : check_(&check), config_(config), xy_(start_W.head<2>()), yaw_(wrapAngle(start_yaw_rad)) {
  config_.validate();
  const auto z = check.groundTruth().groundHeight(start_W.x(), start_W.y(), start_W.z());
  if (!z) throw std::invalid_argument("GroundDriver: no floor under the start");
  z_ = *z;
  std::string why;
  if (!check.allowed(xy_.x(), xy_.y(), z_, &why)) {
    throw std::invalid_argument("GroundDriver: the start is not drivable: " + why);
  }
  updatePose();
}

void GroundDriver::setGoal(const Vec3d& goal_W) { setPath({goal_W}); }

void GroundDriver::setPath(const std::vector<Vec3d>& path_W) {
  std::vector<Vec2d> path;
  for (const Vec3d& p : path_W) {
    if (!p.allFinite()) throw std::invalid_argument("GroundDriver: non-finite path point");
    path.push_back(p.head<2>());
  }
  path_.setPath(std::move(path));
  state_ = path_.empty() ? DriveState::kIdle : DriveState::kDriving;
  path_.advance(xy_, passedRadius());
}

void GroundDriver::clearGoal() {
  path_.clear();
  state_ = DriveState::kIdle;
}

void GroundDriver::step(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("GroundDriver: dt must be > 0");
  double v_des = 0.0, w_des = 0.0;
  if (state_ == DriveState::kDriving) {
    path_.advance(xy_, passedRadius());
    const double to_end = path_.distanceToEnd(xy_);
    if ((path_.path().back() - xy_).norm() <= config_.goal_tolerance_m && path_.onLastSegment()) {
      state_ = DriveState::kArrived;
    } else {
      double carrot_m = config_.lookahead_m;
      const Vec2d d = path_.carrotWithin(xy_, config_.lookahead_m, config_.max_path_deviation_m,
                                         config_.max_path_deviation_m, &carrot_m) -
                      xy_;
      const double err = wrapAngle(std::atan2(d.y(), d.x()) - yaw_);
      w_des = std::clamp(config_.heading_gain * err, -config_.max_angular_radps,
                         config_.max_angular_radps);
      if (std::abs(err) < config_.turn_in_place_rad) {
        // Slow down for the heading error, for a bend (the carrot came nearer: regulated pure
        // pursuit) and to stop at the end of the path.
        v_des = config_.max_linear_mps * std::cos(err) * (carrot_m / config_.lookahead_m);
        v_des = std::min(v_des, std::sqrt(2.0 * config_.max_linear_accel_mps2 *
                                          std::max(0.0, to_end - 0.5 * config_.goal_tolerance_m)));
      }
    }
  }
  const double dv = config_.max_linear_accel_mps2 * dt, dw = config_.max_angular_accel_radps2 * dt;
  v_ += std::clamp(v_des - v_, -dv, dv);
  w_ += std::clamp(w_des - w_, -dw, dw);

  // Integrate in sub-steps; each translation is checked against the ground truth first.
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(v_) * dt / config_.max_substep_m)));
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    const double yaw_mid = yaw_ + 0.5 * w_ * h;
    const Vec2d next = xy_ + v_ * h * Vec2d(std::cos(yaw_mid), std::sin(yaw_mid));
    yaw_ = wrapAngle(yaw_ + w_ * h);
    if (v_ == 0.0) continue;
    std::string why;
    const bool stopped = stuck_ || fallen_;
    if (!check_->allowed(next.x(), next.y(), z_, stopped ? nullptr : &why)) {
      ++refused_steps_;
      if (!stopped) {
        stuck_xy_ = xy_;
        char buf[128];
        const double drop = check_->refusingDrop(next.x(), next.y(), z_);
        if (drop > config_.fall_drop_m) {  // over an edge: on a real robot this is a fall
          fallen_ = true;
          ++fall_events_;
          std::snprintf(buf, sizeof(buf),
                        "drove from (%.2f, %.2f, %.2f) over a drop of %.2f m at (%.2f, %.2f): ",
                        xy_.x(), xy_.y(), z_, drop, next.x(), next.y());
          fall_reason_ = buf + why;
        } else {
          stuck_ = true;
          ++stuck_events_;
          std::snprintf(buf, sizeof(buf),
                        "cannot drive from (%.2f, %.2f, %.2f) to (%.2f, %.2f): ", xy_.x(), xy_.y(),
                        z_, next.x(), next.y());
          stuck_reason_ = buf + why;
        }
      }
      v_ = 0.0;  // the terrain stops the robot (the simulator holds it at the edge)
      break;
    }
    const auto z = check_->groundTruth().groundHeight(next.x(), next.y(), z_);
    distance_m_ += (next - xy_).norm();
    xy_ = next;
    if (z) z_ = *z;
    // One stuck event lasts until the robot got clear of the place it was stopped at.
    if ((stuck_ || fallen_) && (xy_ - stuck_xy_).norm() > kUnstuckDistanceM) {
      stuck_ = fallen_ = false;
    }
  }
  updatePose();
}

double GroundDriver::passedRadius() const {
  return std::min(config_.lookahead_m, kPassedVertexDeviations * config_.max_path_deviation_m);
}

void GroundDriver::updatePose() {
  // Pitch and roll from the floor under the wheels (front / back, left / right), as
  // GroundTrajectory does.
  const RobotModel::Config& husky = check_->robot().config;
  const double hl = 0.4 * husky.length_m, hw = 0.4 * husky.width_m;
  const Vec2d fwd(std::cos(yaw_), std::sin(yaw_)), left(-fwd.y(), fwd.x());
  const GroundTruth& gt = check_->groundTruth();
  auto h = [&](const Vec2d& p) { return gt.groundHeight(p.x(), p.y(), z_).value_or(z_); };
  const double pitch = std::atan2(h(xy_ - hl * fwd) - h(xy_ + hl * fwd), 2.0 * hl);
  const double roll = std::atan2(h(xy_ - hw * left) - h(xy_ + hw * left), 2.0 * hw);
  T_W_B_.linear() =
      (Eigen::AngleAxisd(yaw_, Vec3d::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3d::UnitY()) *
       Eigen::AngleAxisd(roll, Vec3d::UnitX()))
          .toRotationMatrix();
  T_W_B_.translation() = Vec3d(xy_.x(), xy_.y(), z_);
}

}  // namespace me
