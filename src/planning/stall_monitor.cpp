#include "marsupial_explorer/planning/stall_monitor.h"

#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/segment_geometry.h"
#include "marsupial_explorer/common/transform.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace me {
namespace {

/// The point of `path` nearest to p: segment index and the point.
std::pair<std::size_t, Vec3d> nearestOnPath(const std::vector<Vec3d>& path, const Vec3d& p) {
  std::size_t best_k = 0;
  Vec3d best = path.front();
  double best_d = (p - best).norm();
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const Vec3d q = closestOnSegment(p, path[k], path[k + 1]);
    const double d = (p - q).norm();
    if (d < best_d) {
      best_d = d;
      best_k = k;
      best = q;
    }
  }
  return {best_k, best};
}

}  // namespace

void StallMonitorConfig::validate() const {
  check(timeout_s, GE, 0.0, "timeout_s");
  check(min_progress_m, GT, 0.0, "min_progress_m");
  check(min_turn_rad, GT, 0.0, "min_turn_rad");
  check(min_path_m, GT, 0.0, "min_path_m");
  check(keepout_ahead_m, GT, 0.0, "keepout_ahead_m");
  check(keepout_radius_m, GT, 0.0, "keepout_radius_m");
  check(keepout_half_height_m, GT, 0.0, "keepout_half_height_m");
}

StallMonitor::StallMonitor(const StallMonitorConfig& config) : config_(config) {
  config_.validate();
}

void StallMonitor::restart(double t_s, const PlanarPose& robot) {
  since_s_ = t_s;
  reference_ = robot;
}

std::optional<KeepOut> StallMonitor::update(double t_s, const PlanarPose& robot,
                                            const std::vector<Vec3d>& path) {
  if (!std::isfinite(t_s) || !robot.position.allFinite() || !std::isfinite(robot.yaw)) {
    throw std::invalid_argument("StallMonitor: non-finite time or pose");
  }
  if (config_.timeout_s <= 0.0 || path.empty()) {
    since_s_.reset();
    return std::nullopt;
  }
  // The rest of the path from the robot's nearest point on it.
  const auto [k, on_path] = nearestOnPath(path, robot.position);
  double remaining = (path.size() > 1 ? (path[k + 1] - on_path).norm() : 0.0);
  for (std::size_t i = k + 1; i + 1 < path.size(); ++i) remaining += (path[i + 1] - path[i]).norm();
  if (remaining < config_.min_path_m) {
    since_s_.reset();  // told to stand, or arrived
    return std::nullopt;
  }
  if (!since_s_ || t_s < *since_s_ ||
      (robot.position - reference_.position).head<2>().norm() >= config_.min_progress_m ||
      std::abs(wrapAngle(robot.yaw - reference_.yaw)) >= config_.min_turn_rad) {
    restart(t_s, robot);
    return std::nullopt;
  }
  if (t_s - *since_s_ < config_.timeout_s) return std::nullopt;
  // Stalled: keep out of the path keepout_ahead_m ahead of the robot.
  Vec3d centre = path.back();
  double left = config_.keepout_ahead_m;
  Vec3d from = on_path;
  for (std::size_t i = k + 1; i < path.size(); ++i) {
    const double d = (path[i] - from).norm();
    if (d >= left) {
      centre = from + (left / d) * (path[i] - from);
      break;
    }
    left -= d;
    from = path[i];
  }
  ++stalls_;
  restart(t_s, robot);
  KeepOut zone;
  zone.center_W = centre;
  zone.radius_m = config_.keepout_radius_m;
  zone.half_height_m = config_.keepout_half_height_m;
  return zone;
}

}  // namespace me
