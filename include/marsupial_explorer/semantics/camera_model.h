// A calibrated camera as in sensor_msgs/CameraInfo: intrinsics K, image size and distortion
// (plumb_bob k1 k2 p1 p2 k3, rational_polynomial k1 k2 p1 p2 k3 k4 k5 k6, or none). Projects
// camera-frame points to pixels (paper eq. 3, K part) and back. Immutable after construction,
// thread-safe.
#pragma once

#include "marsupial_explorer/common/types.h"

#include <string>
#include <vector>

namespace me {

class CameraModel {
 public:
  struct Config {
    int width = 0;                   //!< image width [px], > 0
    int height = 0;                  //!< image height [px], > 0
    double fx = 0.0;                 //!< focal length along u [px], > 0
    double fy = 0.0;                 //!< focal length along v [px], > 0
    double cx = 0.0;                 //!< principal point u [px]
    double cy = 0.0;                 //!< principal point v [px]
    std::string distortion_model;    //!< "plumb_bob", "rational_polynomial" or "" (none)
    std::vector<double> distortion;  //!< D as in CameraInfo (5 or 8 values; empty = none)
    void validate() const;           //!< throws ConfigError naming the field
  };

  explicit CameraModel(const Config& config);
  const Config& config() const { return config_; }
  int width() const { return config_.width; }
  int height() const { return config_.height; }
  bool hasDistortion() const { return has_distortion_; }

  /// Pixel (u, v) of a point in the optical frame (z forward). False for z <= 0.
  /// Pixel centres are at integer coordinates, as in OpenCV and ROS.
  bool project(const Vec3d& p_C, Vec2d* uv) const;
  /// Normalised distorted coordinates → pixel, and the inverse (iterative undistortion).
  Vec2d distort(const Vec2d& xy_normalized) const;
  Vec2d undistort(const Vec2d& xy_distorted) const;
  /// Ray (x, y, 1) in the optical frame through pixel (u, v).
  Vec3d unproject(const Vec2d& uv) const;
  /// True when (u, v) rounds to a pixel inside the image.
  bool inImage(const Vec2d& uv) const {
    return uv.x() > -0.5 && uv.y() > -0.5 && uv.x() < width() - 0.5 && uv.y() < height() - 0.5;
  }
  bool operator==(const CameraModel& o) const;

 private:
  Config config_;
  double k_[8] = {0, 0, 0, 0, 0, 0, 0, 0};  //!< k1 k2 p1 p2 k3 k4 k5 k6
  bool has_distortion_ = false;
};

}  // namespace me
