#include "marsupial_explorer/mission/aerial_driver.h"

#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/transform.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace me {
namespace {

std::string where(const char* what, const Vec3d& p) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), "%s at (%.2f, %.2f, %.2f)", what, p.x(), p.y(), p.z());
  return buf;
}

}  // namespace

void AerialDriverConfig::validate() const {
  if (!mount_xyz_m.allFinite()) throw ConfigError("mount_xyz_m", "must be finite");
  check(flight_height_m, GT, 0.0, "flight_height_m");
  check(max_speed_mps, GT, 0.0, "max_speed_mps");
  check(max_speed_mps, LE, 10.0, "max_speed_mps");
  check(max_vertical_mps, GT, 0.0, "max_vertical_mps");
  check(max_vertical_mps, LE, max_speed_mps, "max_vertical_mps");
  check(max_accel_mps2, GT, 0.0, "max_accel_mps2");
  check(max_yaw_rate_radps, GT, 0.0, "max_yaw_rate_radps");
  check(radius_m, GT, 0.0, "radius_m");
  check(clearance_margin_m, GE, 0.0, "clearance_margin_m");
  check(lookahead_m, GT, 0.0, "lookahead_m");
  check(endurance_s, GT, 0.0, "endurance_s");
  check(goal_tolerance_m, GT, 0.0, "goal_tolerance_m");
  check(landed_height_m, GT, 0.0, "landed_height_m");
  check(max_substep_m, GT, 0.0, "max_substep_m");
}

const char* aerialStateName(AerialState s) {
  switch (s) {
    case AerialState::kMounted:
      return "mounted";
    case AerialState::kTakingOff:
      return "taking_off";
    case AerialState::kFlying:
      return "flying";
    case AerialState::kLanding:
      return "landing";
    case AerialState::kLanded:
      return "landed";
  }
  return "?";
}

AerialDriver::AerialDriver(const World& world, const AerialDriverConfig& config,
                           const Transform& T_W_G)
    : world_(&world), gt_(world), config_(config) {
  config_.validate();
  if (!isValidTransform(T_W_G)) throw std::invalid_argument("AerialDriver: invalid ground pose");
  T_W_A_ = T_W_G * Eigen::Translation3d(config_.mount_xyz_m);
  yaw_ = yawOf(T_W_G);
}

double AerialDriver::floorBelow(const Vec3d& p) const {
  double z = -std::numeric_limits<double>::infinity();
  for (const GroundLevel& g : world_->groundLevels(p.x(), p.y())) {
    if (g.z_m <= p.z() + 1e-6) z = g.z_m;
  }
  return z;
}

bool AerialDriver::launch() {
  if (state_ != AerialState::kMounted) return false;
  const Vec3d p = T_W_A_.translation();
  double floor_z = p.z() - config_.mount_xyz_m.z(), ceiling = p.z() + config_.flight_height_m;
  for (const GroundLevel& g : world_->groundLevels(p.x(), p.y())) {
    if (g.z_m <= p.z() + 1e-6) {
      floor_z = g.z_m;
      ceiling = g.z_m + g.clearance_m;
    }
  }
  const double need = config_.radius_m + config_.clearance_margin_m;
  takeoff_z_ = std::max(p.z(), std::min(floor_z + config_.flight_height_m, ceiling - need));
  state_ = AerialState::kTakingOff;
  // Level off the mount's pitch and roll.
  T_W_A_.linear() = Eigen::AngleAxisd(yaw_, Vec3d::UnitZ()).toRotationMatrix();
  message_ = where("taking off", p);
  return true;
}

void AerialDriver::setWaypoint(const Vec3d& p_W) {
  if (!p_W.allFinite()) throw std::invalid_argument("AerialDriver: non-finite way point");
  path_.setPath({p_W});
}

void AerialDriver::setPath(const std::vector<Vec3d>& path_W) {
  for (const Vec3d& p : path_W) {
    if (!p.allFinite()) throw std::invalid_argument("AerialDriver: non-finite path point");
  }
  path_.setPath(path_W);
  path_.advance(T_W_A_.translation(), config_.lookahead_m);
}

bool AerialDriver::allowed(const Vec3d& next, double d_next) const {
  const double need = config_.radius_m + config_.clearance_margin_m;
  // Inside the margin (e.g. after a take-off under a low roof) only moves away are allowed.
  if (d_next >= need) return true;
  const Vec3d& here = T_W_A_.translation();
  if (here != clearance_at_) {
    clearance_at_ = here;
    clearance_here_m_ = world_->clearance(here, need);
  }
  return d_next >= clearance_here_m_;
}

Vec3d AerialDriver::slide(const Vec3d& next) const {
  // The flight controller's collision guard: drop the part of the step that goes towards the
  // rock (along the signed distance's gradient) and keep the part along the surface.
  const Vec3d p = T_W_A_.translation();
  constexpr double h = 0.02;
  Vec3d g;
  for (int i = 0; i < 3; ++i) {
    const Vec3d e = Vec3d::Unit(i) * h;
    g[i] = world_->signedDistance(p + e) - world_->signedDistance(p - e);
  }
  if (!(g.norm() > 0.0)) return p;
  g.normalize();
  const Vec3d step = next - p;
  return p + step - std::min(0.0, step.dot(g)) * g;
}

bool AerialDriver::tryMove(const Vec3d& wanted) {
  const Vec3d p = T_W_A_.translation();
  Vec3d next = wanted;
  // The clearance, not the signed distance: that is only a bound where carved volumes join (a
  // shaft's foot 0.3 m into a tunnel's roof: below the margin anywhere in the seam).
  const double need = config_.radius_m + config_.clearance_margin_m;
  double d_next = world_->clearance(next, need);
  if (!allowed(next, d_next)) {
    // Too close ahead: the step is refused, but the guard slides along the rock when that keeps
    // the clearance.
    ++refused_steps_;
    const Vec3d along = slide(wanted);
    const double d_along = world_->clearance(along, need);
    // A slide of under a tenth of the step is no way on: the drone stops (blocked).
    if (!((along - p).norm() > 0.1 * (wanted - p).norm()) || !allowed(along, d_along)) {
      if (!blocked_) {
        char buf[96];
        std::snprintf(buf, sizeof(buf), "refused: clearance %.2f m < %.2f m", d_next,
                      config_.radius_m + config_.clearance_margin_m);
        message_ = where(buf, wanted);
      }
      blocked_ = true;
      return false;
    }
    if (!blocked_ && !sliding_) message_ = where("sliding along the rock", along);
    sliding_ = true;
    next = along;
    d_next = d_along;
  } else {
    sliding_ = false;
  }
  blocked_ = false;
  distance_m_ += (next - p).norm();
  T_W_A_.translation() = next;
  clearance_at_ = next;
  clearance_here_m_ = d_next;
  min_clearance_m_ = std::min(min_clearance_m_, d_next);
  return true;
}

std::optional<Vec3d> AerialDriver::wantedVelocity(const Vec3d& p) {
  Vec3d v_des = Vec3d::Zero();
  const double a = config_.max_accel_mps2;
  if (state_ == AerialState::kTakingOff) {
    const double dz = takeoff_z_ - p.z();
    if (std::abs(dz) < 0.02 && std::abs(vel_.z()) < 0.05) {
      state_ = AerialState::kFlying;
      message_ = where("flying", p);
    } else {
      v_des.z() =
          std::copysign(std::min(config_.max_vertical_mps, std::sqrt(2 * a * std::abs(dz))), dz);
    }
  } else if (state_ == AerialState::kFlying && !path_.empty()) {
    path_.advance(p, config_.lookahead_m);
    const Vec3d d = path_.carrot(p, config_.lookahead_m) - p;
    const double dist = d.norm(), to_end = path_.distanceToEnd(p);
    if (to_end > 0.5 * config_.goal_tolerance_m && dist > 1e-9) {
      v_des = d / dist * std::min(config_.max_speed_mps, std::sqrt(2 * a * to_end));
      if (std::abs(v_des.z()) > config_.max_vertical_mps) {
        v_des *= config_.max_vertical_mps / std::abs(v_des.z());
      }
    }
  } else if (state_ == AerialState::kLanding) {
    const double ground = floorBelow(p) + config_.landed_height_m;
    const double dz = ground - p.z();
    if (vel_.head<2>().norm() < 0.05 && std::abs(dz) < 0.02) {
      state_ = AerialState::kLanded;
      vel_.setZero();
      message_ = where("landed: endurance spent", p);
      return std::nullopt;
    }
    // Stop first, then descend.
    if (vel_.head<2>().norm() < 0.05) {
      v_des.z() =
          std::copysign(std::min(config_.max_vertical_mps, std::sqrt(2 * a * std::abs(dz))), dz);
    }
  }
  return v_des;
}

void AerialDriver::moveBy(const Vec3d& delta) {
  // In checked sub-steps. Landing descends onto the floor on purpose: no margin check.
  const int n = std::max(1, static_cast<int>(std::ceil(delta.norm() / config_.max_substep_m)));
  for (int i = 0; i < n && delta.norm() > 0.0; ++i) {
    const Vec3d next = T_W_A_.translation() + delta / n;
    if (state_ == AerialState::kLanding) {
      T_W_A_.translation() = next;
      distance_m_ += delta.norm() / n;
    } else if (!tryMove(next)) {
      vel_.setZero();
      break;
    }
  }
}

void AerialDriver::step(double dt, const Transform& T_W_G) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("AerialDriver: dt must be > 0");
  if (state_ == AerialState::kMounted) {
    T_W_A_ = T_W_G * Eigen::Translation3d(config_.mount_xyz_m);
    yaw_ = yawOf(T_W_G);
    return;
  }
  if (state_ == AerialState::kLanded) {
    vel_.setZero();
    return;
  }
  const Vec3d p = T_W_A_.translation();
  if (airborne()) {
    flight_time_s_ += dt;
    if (flight_time_s_ >= config_.endurance_s) {
      state_ = AerialState::kLanding;
      char buf[64];
      std::snprintf(buf, sizeof(buf), "endurance of %.0f s spent: landing", config_.endurance_s);
      message_ = where(buf, p);
    }
  }
  const std::optional<Vec3d> v_des = wantedVelocity(p);
  if (!v_des) return;  // just landed
  const double a = config_.max_accel_mps2;
  Vec3d dv = *v_des - vel_;
  if (dv.norm() > a * dt) dv *= a * dt / dv.norm();
  vel_ += dv;
  if (vel_.norm() > config_.max_speed_mps) vel_ *= config_.max_speed_mps / vel_.norm();
  moveBy(vel_ * dt);
  max_speed_ = std::max(max_speed_, vel_.norm());
  // Face the horizontal motion, at most max_yaw_rate.
  if (vel_.head<2>().norm() > 0.1) {
    const double err = wrapAngle(std::atan2(vel_.y(), vel_.x()) - yaw_);
    const double lim = config_.max_yaw_rate_radps * dt;
    yaw_ = wrapAngle(yaw_ + std::clamp(err, -lim, lim));
  }
  T_W_A_.linear() = Eigen::AngleAxisd(yaw_, Vec3d::UnitZ()).toRotationMatrix();
}

}  // namespace me
