// Surface normals and slope from an organised depth image (paper §III-B): the depth pixels are
// back-projected through the camera model, averaged over a square window (integral image, valid
// pixels only), and the normal at each pixel is the cross product of the smoothed neighbours'
// differences. The slope θ is the angle between the normal and "up" (against gravity) given the
// camera's orientation. Not thread-safe (caches rays and scratch images); one per thread.
#pragma once

#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/semantics/camera_model.h"

#include <opencv2/core.hpp>

#include <memory>

namespace me {

class NormalEstimator {
 public:
  struct Config {
    int smoothing_radius_px = 3;       //!< half width of the averaging window [px], >= 1
    int difference_radius_px = 3;      //!< distance of the neighbours crossed [px], >= 1
    double min_valid_fraction = 0.5;   //!< valid pixels needed in a window [-], in (0, 1]
    double min_depth_m = 0.1;          //!< nearer depth is invalid [m], >= 0
    double max_depth_m = 20.0;         //!< farther depth is invalid [m], > min_depth_m
    double max_depth_jump_rel = 0.25;  //!< neighbours differing more (relative) → no normal
    void validate() const;
  };

  explicit NormalEstimator(const Config& config);
  const Config& config() const { return config_; }

  /// Slope θ [rad] in [0, π] per pixel (CV_32FC1, NaN where unknown) of a depth image in metres
  /// (CV_32FC1, 0 or NaN = no return) seen by `camera`; `up_C` is the unit vector against gravity
  /// in the camera's optical frame. Normals (CV_32FC3, camera frame, facing the camera) optional.
  /// Throws std::invalid_argument when the depth does not match the camera's size or type.
  void computeSlope(const cv::Mat& depth_m, const CameraModel& camera, const Vec3d& up_C,
                    cv::Mat* slope_rad, cv::Mat* normals_C = nullptr);

 private:
  void updateRays(const CameraModel& camera);

  Config config_;
  std::unique_ptr<CameraModel> ray_camera_;  //!< the camera the rays were made for
  cv::Mat rays_;                             //!< CV_32FC2: (x, y) of the ray (x, y, 1) per pixel
  cv::Mat points_, sums_;                    //!< scratch: CV_32FC4 (x, y, z, valid), smoothed
};

/// Depth in metres (CV_32FC1) from a 16UC1 image in `scale_m` units (0 = none) or a 32FC1 copy.
cv::Mat depthToMeters(const cv::Mat& depth, double scale_m = 0.001);

}  // namespace me
