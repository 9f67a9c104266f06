#include "marsupial_explorer/semantics/normal_estimator.h"

#include "marsupial_explorer/common/config_check.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>

namespace me {

namespace {
/// acos with |error| < 7e-5 rad (Abramowitz & Stegun 4.4.45), ~5x faster than std::acos.
inline float fastAcos(float x) {
  const float a = std::min(1.f, std::abs(x));
  const float r =
      std::sqrt(1.f - a) * (1.5707288f + a * (-0.2121144f + a * (0.0742610f - 0.0187293f * a)));
  return x >= 0.f ? r : static_cast<float>(M_PI) - r;
}
}  // namespace

void NormalEstimator::Config::validate() const {
  check(smoothing_radius_px, GE, 1, "smoothing_radius_px");
  check(difference_radius_px, GE, 1, "difference_radius_px");
  check(min_valid_fraction, GT, 0.0, "min_valid_fraction");
  check(min_valid_fraction, LE, 1.0, "min_valid_fraction");
  check(min_depth_m, GE, 0.0, "min_depth_m");
  check(max_depth_m, GT, min_depth_m, "max_depth_m");
  check(max_depth_jump_rel, GT, 0.0, "max_depth_jump_rel");
}

NormalEstimator::NormalEstimator(const Config& config) : config_(config) { config_.validate(); }

void NormalEstimator::updateRays(const CameraModel& camera) {
  if (ray_camera_ && *ray_camera_ == camera) return;
  rays_.create(camera.height(), camera.width(), CV_32FC2);
  for (int v = 0; v < camera.height(); ++v) {
    auto* row = rays_.ptr<cv::Vec2f>(v);
    for (int u = 0; u < camera.width(); ++u) {
      const Vec3d ray = camera.unproject(Vec2d(u, v));
      row[u] = cv::Vec2f(static_cast<float>(ray.x()), static_cast<float>(ray.y()));
    }
  }
  ray_camera_ = std::make_unique<CameraModel>(camera);
}

void NormalEstimator::computeSlope(const cv::Mat& depth_m, const CameraModel& camera,
                                   const Vec3d& up_C, cv::Mat* slope_rad, cv::Mat* normals_C) {
  if (depth_m.type() != CV_32FC1) {
    throw std::invalid_argument("NormalEstimator: depth must be CV_32FC1 in metres");
  }
  if (depth_m.cols != camera.width() || depth_m.rows != camera.height()) {
    throw std::invalid_argument("NormalEstimator: depth is " + std::to_string(depth_m.cols) + "x" +
                                std::to_string(depth_m.rows) + " but the camera is " +
                                std::to_string(camera.width()) + "x" +
                                std::to_string(camera.height()));
  }
  updateRays(camera);
  const int W = depth_m.cols, H = depth_m.rows;
  const float zmin = static_cast<float>(config_.min_depth_m);
  const float zmax = static_cast<float>(config_.max_depth_m);
  // 1. Back-project valid pixels to (x, y, z, 1); invalid ones to zeros.
  points_.create(H, W, CV_32FC4);
  for (int v = 0; v < H; ++v) {
    const float* d = depth_m.ptr<float>(v);
    const auto* ray = rays_.ptr<cv::Vec2f>(v);
    auto* p = points_.ptr<cv::Vec4f>(v);
    for (int u = 0; u < W; ++u) {
      const float z = d[u];
      p[u] = (z >= zmin && z <= zmax) ? cv::Vec4f(ray[u][0] * z, ray[u][1] * z, z, 1.f)
                                      : cv::Vec4f(0.f, 0.f, 0.f, 0.f);
    }
  }
  // 2. Window sums (running sums: O(1) per pixel whatever the radius).
  const int k = 2 * config_.smoothing_radius_px + 1;
  cv::boxFilter(points_, sums_, CV_32F, cv::Size(k, k), cv::Point(-1, -1), false,
                cv::BORDER_CONSTANT);
  const float min_count = static_cast<float>(config_.min_valid_fraction * k * k);
  // Window means in place; w = 1 marks a window with enough valid pixels.
  for (int v = 0; v < H; ++v) {
    auto* s = sums_.ptr<cv::Vec4f>(v);
    for (int u = 0; u < W; ++u) {
      const float n = s[u][3];
      if (n >= min_count) {
        const float inv = 1.f / n;
        s[u] = cv::Vec4f(s[u][0] * inv, s[u][1] * inv, s[u][2] * inv, 1.f);
      } else {
        s[u][3] = 0.f;
      }
    }
  }
  // 3. Normal = (p(u+d) - p(u-d)) x (p(v+d) - p(v-d)) on the window means.
  slope_rad->create(H, W, CV_32FC1);
  slope_rad->setTo(kUnknownF);
  if (normals_C) {
    normals_C->create(H, W, CV_32FC3);
    normals_C->setTo(cv::Scalar::all(kUnknownF));
  }
  const int dr = config_.difference_radius_px;
  const float jump = static_cast<float>(config_.max_depth_jump_rel);
  const Vec3f up = up_C.normalized().cast<float>();
  for (int v = dr; v < H - dr; ++v) {
    const auto* row = sums_.ptr<cv::Vec4f>(v);
    const auto* up_row = sums_.ptr<cv::Vec4f>(v - dr);
    const auto* down_row = sums_.ptr<cv::Vec4f>(v + dr);
    float* out = slope_rad->ptr<float>(v);
    for (int u = dr; u < W - dr; ++u) {
      const cv::Vec4f &c = row[u], &l = row[u - dr], &r = row[u + dr], &t = up_row[u],
                      &b = down_row[u];
      if (c[3] == 0.f || l[3] == 0.f || r[3] == 0.f || t[3] == 0.f || b[3] == 0.f) continue;
      const float lim = jump * c[2];
      if (std::abs(r[2] - l[2]) > lim || std::abs(b[2] - t[2]) > lim) continue;
      const Vec3f dx(r[0] - l[0], r[1] - l[1], r[2] - l[2]);
      const Vec3f dy(b[0] - t[0], b[1] - t[1], b[2] - t[2]);
      Vec3f n = dx.cross(dy);
      const float norm2 = n.squaredNorm();
      if (!(norm2 > 0.f)) continue;
      n /= std::sqrt(norm2);
      if (n.x() * c[0] + n.y() * c[1] + n.z() * c[2] > 0.f) n = -n;  // face the camera
      out[u] = fastAcos(n.dot(up));
      if (normals_C) normals_C->at<cv::Vec3f>(v, u) = cv::Vec3f(n.x(), n.y(), n.z());
    }
  }
}

cv::Mat depthToMeters(const cv::Mat& depth, double scale_m) {
  cv::Mat out;
  if (depth.type() == CV_16UC1) {
    depth.convertTo(out, CV_32FC1, scale_m);
  } else if (depth.type() == CV_32FC1) {
    out = depth.clone();
  } else {
    throw std::invalid_argument("depth image must be 16UC1 (scaled) or 32FC1 [m]");
  }
  return out;
}

}  // namespace me
