#include "marsupial_explorer/semantics/semantic_fusion.h"

#include "marsupial_explorer/common/colormap.h"
#include "marsupial_explorer/common/config_check.h"

#include <stdexcept>

namespace me {

void SemanticFusion::Config::validate() const {
  normals.validate();
  decay.validate();
  projector.validate();
  checkInRange(min_confidence, 0.0, 1.0, "min_confidence");
}

SemanticFusion::SemanticFusion(const Config& config)
    : config_(config),
      normals_(config.normals),
      decay_(config.decay),
      projector_(config.projector) {
  config_.validate();
}

SemanticFrame SemanticFusion::makeFrame(const Segmentation& seg, const cv::Mat& depth_m,
                                        const CameraModel& camera, const Vec3d& up_C) {
  const cv::Size size(camera.width(), camera.height());
  if (seg.labels.size() != size) {
    throw std::invalid_argument("SemanticFusion: the segmentation is " +
                                std::to_string(seg.labels.cols) + "x" +
                                std::to_string(seg.labels.rows) + " but the camera is " +
                                std::to_string(size.width) + "x" + std::to_string(size.height));
  }
  SemanticFrame frame;
  frame.labels = seg.labels;
  if (config_.min_confidence > 0.0 && !seg.confidence.empty()) {
    frame.labels = seg.labels.clone();
    frame.labels.setTo(kNoTerrainClass, seg.confidence < config_.min_confidence);
  }
  if (depth_m.empty()) {
    slope_ = cv::Mat::zeros(size, CV_32FC1);  // no depth: flat, no occlusion test
  } else {
    normals_.computeSlope(depth_m, camera, up_C, &slope_);
    frame.depth_m = depth_m;
  }
  decay_.computeImage(frame.labels, slope_, &frame.traversability);  // paper eq. 2
  return frame;
}

ProjectionStats SemanticFusion::fuse(const Segmentation& seg, const cv::Mat& depth_m,
                                     const CameraModel& camera, const Vec3d& up_C,
                                     const std::vector<PointXyzi>& points_L, const Transform& T_C_L,
                                     const Transform& T_W_L, std::vector<SemanticPoint>* out,
                                     SemanticFrame* frame_out) {
  SemanticFrame frame = makeFrame(seg, depth_m, camera, up_C);
  const ProjectionStats stats = projector_.project(points_L, T_C_L, T_W_L, camera, frame, out);
  if (frame_out) *frame_out = std::move(frame);
  return stats;
}

cv::Mat colorizeTraversability(const cv::Mat& t) {
  cv::Mat out(t.size(), CV_8UC3);
  for (int r = 0; r < t.rows; ++r) {
    const float* in = t.ptr<float>(r);
    auto* o = out.ptr<cv::Vec3b>(r);
    for (int c = 0; c < t.cols; ++c) {
      const Rgb rgb = traversabilityColor(in[c]);
      o[c] = cv::Vec3b(static_cast<std::uint8_t>(rgb.r * 255.f + 0.5f),
                       static_cast<std::uint8_t>(rgb.g * 255.f + 0.5f),
                       static_cast<std::uint8_t>(rgb.b * 255.f + 0.5f));
    }
  }
  return out;
}

}  // namespace me
