#include "marsupial_explorer/semantics/camera_model.h"

#include "marsupial_explorer/common/config_check.h"

#include <cmath>

namespace me {

void CameraModel::Config::validate() const {
  check(width, GT, 0, "width");
  check(height, GT, 0, "height");
  check(fx, GT, 0.0, "fx (focal length K[0])");
  check(fy, GT, 0.0, "fy (focal length K[4])");
  check(cx, GE, -1e9, "cx");
  check(cy, GE, -1e9, "cy");
  checkOneOf(distortion_model, {"plumb_bob", "rational_polynomial", "", "none"},
             "distortion_model");
  if (distortion_model == "plumb_bob" && !distortion.empty() && distortion.size() != 5) {
    throw ConfigError("distortion", "has " + std::to_string(distortion.size()) +
                                        " coefficients, plumb_bob needs 5");
  }
  if (distortion_model == "rational_polynomial" && distortion.size() != 8) {
    throw ConfigError("distortion", "has " + std::to_string(distortion.size()) +
                                        " coefficients, rational_polynomial needs 8");
  }
  for (double d : distortion) check(d, GE, -1e9, "distortion");
}

CameraModel::CameraModel(const Config& config) : config_(config) {
  config_.validate();
  for (std::size_t i = 0; i < config_.distortion.size() && i < 8; ++i) {
    k_[i] = config_.distortion[i];
    if (k_[i] != 0.0) has_distortion_ = true;
  }
}

Vec2d CameraModel::distort(const Vec2d& xy) const {
  if (!has_distortion_) return xy;
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
  const double radial =
      (1.0 + k_[0] * r2 + k_[1] * r4 + k_[4] * r6) / (1.0 + k_[5] * r2 + k_[6] * r4 + k_[7] * r6);
  const double p1 = k_[2], p2 = k_[3];
  return Vec2d(x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
               y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y);
}

Vec2d CameraModel::undistort(const Vec2d& xy_d) const {
  if (!has_distortion_) return xy_d;
  // Fixed-point iteration with a Newton-free correction, as OpenCV's undistortPoints.
  Vec2d xy = xy_d;
  for (int i = 0; i < 20; ++i) {
    const Vec2d err = distort(xy) - xy_d;
    xy -= err;
    if (err.squaredNorm() < 1e-20) break;
  }
  return xy;
}

bool CameraModel::project(const Vec3d& p_C, Vec2d* uv) const {
  if (!(p_C.z() > 0.0)) return false;
  const Vec2d xy = distort(Vec2d(p_C.x() / p_C.z(), p_C.y() / p_C.z()));
  *uv = Vec2d(config_.fx * xy.x() + config_.cx, config_.fy * xy.y() + config_.cy);
  return true;
}

Vec3d CameraModel::unproject(const Vec2d& uv) const {
  const Vec2d xy_d((uv.x() - config_.cx) / config_.fx, (uv.y() - config_.cy) / config_.fy);
  const Vec2d xy = undistort(xy_d);
  return Vec3d(xy.x(), xy.y(), 1.0);
}

bool CameraModel::operator==(const CameraModel& o) const {
  const Config &a = config_, &b = o.config_;
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy &&
         a.cx == b.cx && a.cy == b.cy && a.distortion == b.distortion &&
         a.distortion_model == b.distortion_model;
}

}  // namespace me
