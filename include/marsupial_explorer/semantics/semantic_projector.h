// Projects LiDAR points into the camera (paper eq. 3: u = K [R|t] p_L) and gives each one the
// semantic traversability T^s and terrain label of its pixel, with an occlusion test against the
// depth image: a point farther than the depth at its pixel plus a tolerance is occluded and gets
// no semantic value. Points outside the image, behind the camera or occluded keep NaN and label
// 255. Output points are in the world frame. Immutable after construction, thread-safe.
#pragma once

#include "marsupial_explorer/common/terrain_class.h"
#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/semantics/camera_model.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace me {

/// One output point: position in the world frame and its semantics.
struct SemanticPoint {
  float x = 0.f, y = 0.f, z = 0.f;  //!< world frame [m]
  float intensity = 0.f;
  float traversability = kUnknownF;      //!< T^s in [0, 1], NaN = no semantic value
  std::uint8_t label = kNoTerrainClass;  //!< TerrainClass 0..3, 255 none
};

/// One input point in the LiDAR frame.
struct PointXyzi {
  float x = 0.f, y = 0.f, z = 0.f;  //!< LiDAR frame [m]
  float intensity = 0.f;
};

struct ProjectionStats {
  std::size_t points = 0;    //!< input points
  std::size_t in_image = 0;  //!< in front of the camera and inside the image
  std::size_t occluded = 0;  //!< in the image but behind the depth surface
  std::size_t no_value = 0;  //!< in the image, visible, but the pixel has no T^s / label
  std::size_t labelled = 0;  //!< got a semantic value
  double labelledFraction() const { return points ? double(labelled) / double(points) : 0.0; }
};

/// The per-pixel inputs of one camera frame, all of the camera's size.
struct SemanticFrame {
  cv::Mat traversability;  //!< CV_32FC1 T^s, NaN = unknown
  cv::Mat labels;          //!< CV_8UC1 0..3 / 255
  cv::Mat depth_m;         //!< CV_32FC1 aligned depth [m] (0/NaN = none); empty = no occlusion test
};

class SemanticProjector {
 public:
  struct Config {
    double min_range_m = 0.2;               //!< points nearer the camera are skipped [m], >= 0
    double occlusion_tolerance_m = 0.15;    //!< depth margin before a point is occluded [m], >= 0
    double occlusion_tolerance_rel = 0.03;  //!< plus this fraction of the depth [-], >= 0
    bool occlusion_without_depth = true;    //!< a pixel without depth does not occlude
    void validate() const;
  };

  explicit SemanticProjector(const Config& config);
  const Config& config() const { return config_; }

  /// Paper eq. 3 with T_C_L = [R|t] (LiDAR at its stamp → camera at the image's stamp); outputs
  /// p_W = T_W_L p_L. Throws std::invalid_argument if the frame's images do not match the camera.
  ProjectionStats project(const std::vector<PointXyzi>& points_L, const Transform& T_C_L,
                          const Transform& T_W_L, const CameraModel& camera,
                          const SemanticFrame& frame, std::vector<SemanticPoint>* out) const;

 private:
  Config config_;
};

}  // namespace me
