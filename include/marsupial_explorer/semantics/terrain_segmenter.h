// The interface of the terrain segmentation backends (paper §III-B): one image in, a per-pixel
// terrain class (me::TerrainClass as 0..3, kNoTerrainClass = 255 for "none") and its confidence
// out. Implementations say whether they are thread-safe.
#pragma once

#include "marsupial_explorer/common/terrain_class.h"

#include <opencv2/core.hpp>

#include <string>

namespace me {

/// Per-pixel result, both images of the input's size.
struct Segmentation {
  cv::Mat labels;      //!< CV_8UC1: 0 untraversable, 1 undesirable, 2 rough, 3 optimal, 255 none
  cv::Mat confidence;  //!< CV_32FC1 in [0, 1]
};

class TerrainSegmenter {
 public:
  virtual ~TerrainSegmenter() = default;
  /// What the backend expects: "rgb8" (CV_8UC3, R G B order) for networks, "mono8/mono16" ids for
  /// label images.
  virtual std::string expectedInput() const = 0;
  /// Segments one image. Throws std::invalid_argument on an image of the wrong type or size.
  virtual Segmentation segment(const cv::Mat& image) = 0;
};

}  // namespace me
