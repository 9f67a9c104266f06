// One camera frame's semantic traversability image (paper §III-B): segmentation labels (with a
// confidence threshold) + slope from the depth image's normals → T^s per pixel (eq. 2), ready for
// SemanticProjector (eq. 3). Used by semantic_fusion_node, semantic_project and the benchmark.
// Not thread-safe (owns a NormalEstimator); one per thread.
#pragma once

#include "marsupial_explorer/semantics/normal_estimator.h"
#include "marsupial_explorer/semantics/semantic_projector.h"
#include "marsupial_explorer/semantics/terrain_segmenter.h"
#include "marsupial_explorer/semantics/traversability_decay.h"

namespace me {

class SemanticFusion {
 public:
  struct Config {
    NormalEstimator::Config normals;
    TraversabilityDecay::Config decay;
    SemanticProjector::Config projector;
    double min_confidence = 0.0;  //!< pixels below it get no class [-], in [0, 1]
    void validate() const;
  };

  explicit SemanticFusion(const Config& config);
  const Config& config() const { return config_; }

  /// T^s and labels of one frame. `depth_m` empty: θ = 0 everywhere and no occlusion test.
  SemanticFrame makeFrame(const Segmentation& segmentation, const cv::Mat& depth_m,
                          const CameraModel& camera, const Vec3d& up_C);

  /// makeFrame + projection of a cloud.
  ProjectionStats fuse(const Segmentation& segmentation, const cv::Mat& depth_m,
                       const CameraModel& camera, const Vec3d& up_C,
                       const std::vector<PointXyzi>& points_L, const Transform& T_C_L,
                       const Transform& T_W_L, std::vector<SemanticPoint>* out,
                       SemanticFrame* frame_out = nullptr);

 private:
  Config config_;
  NormalEstimator normals_;
  TraversabilityDecay decay_;
  SemanticProjector projector_;
  cv::Mat slope_;
};

/// An RGB visualisation (CV_8UC3) of a T^s image: red 0 → green 1, unknown grey.
cv::Mat colorizeTraversability(const cv::Mat& traversability);

}  // namespace me
