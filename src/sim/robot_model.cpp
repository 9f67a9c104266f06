#include "marsupial_explorer/sim/robot_model.h"

#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/transform.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace me {
namespace {
constexpr double kDeg = M_PI / 180.0;
}

void RobotModel::Config::validate() const {
  check(length_m, GT, 0.0, "length_m");
  check(width_m, GT, 0.0, "width_m");
  check(height_m, GT, 0.0, "height_m");
  check(diameter_m, GT, 0.0, "diameter_m");
  checkInRange(max_slope_deg, 0.0, 89.0, "max_slope_deg");
  check(max_step_m, GE, 0.0, "max_step_m");
  checkInRange(camera_pitch_deg, -89.0, 89.0, "camera_pitch_deg");
}

RobotModel RobotModel::husky() {
  RobotModel r;
  r.config.validate();
  return r;
}

RobotModel RobotModel::aerial() {
  RobotModel r;
  r.config.name = "aerial";
  r.config.aerial = true;
  r.config.length_m = r.config.width_m = r.config.diameter_m = 0.5;
  r.config.height_m = 0.3;
  r.config.lidar_xyz_m = Vec3d(0.0, 0.0, 0.1);
  r.config.camera_xyz_m = Vec3d(0.15, 0.0, 0.0);
  r.config.validate();
  return r;
}

Transform RobotModel::T_B_L() const {
  Transform T = Transform::Identity();
  T.translation() = config.lidar_xyz_m;
  return T;
}

Transform RobotModel::T_B_C() const {
  // Optical axes in base axes: z_C = x_B, x_C = -y_B, y_C = -z_B; then pitch down about y_B.
  Mat3d R_B_C;
  R_B_C << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Mat3d pitch = Eigen::AngleAxisd(config.camera_pitch_deg * kDeg, Vec3d::UnitY()).matrix();
  Transform T = Transform::Identity();
  T.linear() = pitch * R_B_C;
  T.translation() = config.camera_xyz_m;
  return T;
}

Reachability::Config RobotModel::reachabilityConfig(double resolution_m) const {
  Reachability::Config c;
  c.resolution_m = resolution_m;
  c.footprint_radius_m = 0.5 * config.width_m + 0.05;
  c.robot_height_m = config.height_m;
  c.max_slope_rad = config.max_slope_deg * kDeg;
  c.max_step_m = config.max_step_m;
  return c;
}

void OdometryModel::Config::validate() const {
  check(scale_noise, GE, 0.0, "scale_noise");
  check(yaw_noise_rad_per_m, GE, 0.0, "yaw_noise_rad_per_m");
}

OdometryModel::OdometryModel(const Config& config, std::uint64_t seed)
    : config_(config), rng_(seed * 0x94D049BB133111EBull + 99) {
  config_.validate();
}

Transform OdometryModel::update(const Transform& T_W_B) {
  if (!started_ || (config_.scale_noise == 0.0 && config_.yaw_noise_rad_per_m == 0.0)) {
    started_ = true;
    T_W_B_prev_ = T_W_B;
    T_O_B_ = T_W_B;  // no drift: odometry equals the truth exactly
    return T_O_B_;
  }
  Transform delta = T_W_B_prev_.inverse() * T_W_B;
  const double dist = delta.translation().norm();
  delta.translation() *= 1.0 + config_.scale_noise * rng_.normal();
  const double dyaw = config_.yaw_noise_rad_per_m * std::sqrt(dist) * rng_.normal();
  delta.linear() = Eigen::AngleAxisd(dyaw, Vec3d::UnitZ()).matrix() * delta.linear();
  T_O_B_ = T_O_B_ * delta;
  T_W_B_prev_ = T_W_B;
  return T_O_B_;
}

void GroundTrajectory::Config::validate() const {
  check(speed_mps, GT, 0.0, "speed_mps");
  check(turn_blend_m, GE, 0.0, "turn_blend_m");
}

GroundTrajectory::GroundTrajectory(const GroundTruth& gt, const RobotModel& robot,
                                   std::vector<Vec2d> waypoints, double start_z_m,
                                   const Config& config)
    : gt_(&gt), robot_(robot), wps_(std::move(waypoints)), config_(config) {
  config_.validate();
  if (wps_.empty()) throw std::invalid_argument("GroundTrajectory: no waypoints");
  if (wps_.size() == 1) wps_.push_back(wps_[0] + Vec2d(1e-3, 0.0));
  cumulative_.push_back(0.0);
  for (std::size_t i = 1; i < wps_.size(); ++i) {
    cumulative_.push_back(cumulative_.back() + (wps_[i] - wps_[i - 1]).norm());
  }
  // Floor heights along the path, following the level the robot is on.
  double z = start_z_m;
  const int n = static_cast<int>(std::ceil(lengthM() / sample_step_m_)) + 1;
  std::size_t seg = 0;
  for (int i = 0; i < n; ++i) {
    const double s = std::min(lengthM(), i * sample_step_m_);
    while (seg + 2 < wps_.size() && s > cumulative_[seg + 1]) ++seg;
    const double len = cumulative_[seg + 1] - cumulative_[seg];
    const double a = len > 0.0 ? (s - cumulative_[seg]) / len : 0.0;
    const Vec2d p = wps_[seg] + a * (wps_[seg + 1] - wps_[seg]);
    const auto h = gt_->groundHeight(p.x(), p.y(), z);
    if (!h) {
      throw std::invalid_argument("GroundTrajectory: no floor under the route at (" +
                                  std::to_string(p.x()) + ", " + std::to_string(p.y()) + ")");
    }
    z = *h;
    floor_z_.push_back(z);
  }
}

Transform GroundTrajectory::pose(double t_s) const {
  const double s = std::clamp(t_s * config_.speed_mps, 0.0, lengthM());
  std::size_t seg = 0;
  while (seg + 2 < wps_.size() && s > cumulative_[seg + 1]) ++seg;
  const double len = cumulative_[seg + 1] - cumulative_[seg];
  const double a = len > 0.0 ? (s - cumulative_[seg]) / len : 0.0;
  const Vec2d xy = wps_[seg] + a * (wps_[seg + 1] - wps_[seg]);
  const double fi = s / sample_step_m_;
  const std::size_t i0 = std::min(floor_z_.size() - 1, static_cast<std::size_t>(fi));
  const std::size_t i1 = std::min(floor_z_.size() - 1, i0 + 1);
  const double z = floor_z_[i0] + (fi - i0) * (floor_z_[i1] - floor_z_[i0]);
  // Heading: the segment's, blended with the neighbour's near a waypoint.
  auto segYaw = [&](std::size_t k) {
    const Vec2d d = wps_[k + 1] - wps_[k];
    return std::atan2(d.y(), d.x());
  };
  double yaw = segYaw(seg);
  const double half = 0.5 * config_.turn_blend_m;
  if (seg + 2 < wps_.size() && cumulative_[seg + 1] - s < half) {
    const double w = 0.5 * (1.0 - (cumulative_[seg + 1] - s) / half);
    yaw += w * wrapAngle(segYaw(seg + 1) - yaw);
  } else if (seg > 0 && s - cumulative_[seg] < half) {
    const double w = 0.5 * (1.0 - (s - cumulative_[seg]) / half);
    yaw += w * wrapAngle(segYaw(seg - 1) - yaw);
  }
  // Pitch and roll from the floor under the wheels (front/back, left/right).
  const double hl = 0.4 * robot_.config.length_m, hw = 0.4 * robot_.config.width_m;
  const Vec2d fwd(std::cos(yaw), std::sin(yaw)), left(-fwd.y(), fwd.x());
  auto h = [&](const Vec2d& p) { return gt_->groundHeight(p.x(), p.y(), z).value_or(z); };
  const double pitch = std::atan2(h(xy - hl * fwd) - h(xy + hl * fwd), 2.0 * hl);
  const double roll = std::atan2(h(xy - hw * left) - h(xy + hw * left), 2.0 * hw);
  Transform T = Transform::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Vec3d::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3d::UnitY()) *
                Eigen::AngleAxisd(roll, Vec3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Vec3d(xy.x(), xy.y(), z);
  return T;
}

}  // namespace me
