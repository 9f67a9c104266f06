#include "marsupial_explorer/semantics/semantic_projector.h"

#include "marsupial_explorer/common/config_check.h"

#include <cmath>
#include <stdexcept>

namespace me {

void SemanticProjector::Config::validate() const {
  check(min_range_m, GE, 0.0, "min_range_m");
  check(occlusion_tolerance_m, GE, 0.0, "occlusion_tolerance_m");
  check(occlusion_tolerance_rel, GE, 0.0, "occlusion_tolerance_rel");
}

SemanticProjector::SemanticProjector(const Config& config) : config_(config) { config_.validate(); }

namespace {
void checkFrame(const SemanticFrame& f, const CameraModel& cam) {
  const cv::Size size(cam.width(), cam.height());
  if (f.traversability.type() != CV_32FC1 || f.traversability.size() != size) {
    throw std::invalid_argument("SemanticProjector: traversability must be CV_32FC1 of the camera");
  }
  if (f.labels.type() != CV_8UC1 || f.labels.size() != size) {
    throw std::invalid_argument("SemanticProjector: labels must be CV_8UC1 of the camera's size");
  }
  if (!f.depth_m.empty() && (f.depth_m.type() != CV_32FC1 || f.depth_m.size() != size)) {
    throw std::invalid_argument("SemanticProjector: depth must be CV_32FC1 of the camera's size");
  }
}
}  // namespace

ProjectionStats SemanticProjector::project(const std::vector<PointXyzi>& points_L,
                                           const Transform& T_C_L, const Transform& T_W_L,
                                           const CameraModel& camera, const SemanticFrame& frame,
                                           std::vector<SemanticPoint>* out) const {
  checkFrame(frame, camera);
  ProjectionStats stats;
  stats.points = points_L.size();
  out->resize(points_L.size());
  const Eigen::Matrix3f R_C_L = T_C_L.linear().cast<float>();
  const Vec3f t_C_L = T_C_L.translation().cast<float>();
  const Eigen::Matrix3f R_W_L = T_W_L.linear().cast<float>();
  const Vec3f t_W_L = T_W_L.translation().cast<float>();
  const bool occlusion = !frame.depth_m.empty();
  const double min_z = std::max(config_.min_range_m, 1e-6);
  for (std::size_t i = 0; i < points_L.size(); ++i) {
    const PointXyzi& in = points_L[i];
    SemanticPoint& o = (*out)[i];
    const Vec3f p_L(in.x, in.y, in.z);
    const Vec3f p_W = R_W_L * p_L + t_W_L;
    o = SemanticPoint{p_W.x(), p_W.y(), p_W.z(), in.intensity, kUnknownF, kNoTerrainClass};
    if (!p_L.allFinite()) continue;
    const Vec3d p_C = (R_C_L * p_L + t_C_L).cast<double>();  // [R|t] of paper eq. 3
    Vec2d uv;
    if (p_C.z() < min_z || !camera.project(p_C, &uv) || !camera.inImage(uv)) continue;
    ++stats.in_image;
    const int u = static_cast<int>(std::lround(uv.x()));
    const int v = static_cast<int>(std::lround(uv.y()));
    if (occlusion) {
      const float d = frame.depth_m.at<float>(v, u);
      const bool has_depth = std::isfinite(d) && d > 0.f;
      if (has_depth) {
        const double tol = config_.occlusion_tolerance_m + config_.occlusion_tolerance_rel * d;
        if (p_C.z() > d + tol) {
          ++stats.occluded;
          continue;
        }
      } else if (!config_.occlusion_without_depth) {
        ++stats.occluded;
        continue;
      }
    }
    const float t = frame.traversability.at<float>(v, u);
    const std::uint8_t label = frame.labels.at<std::uint8_t>(v, u);
    if (std::isnan(t) || label == kNoTerrainClass) {
      ++stats.no_value;
      continue;
    }
    o.traversability = t;
    o.label = label;
    ++stats.labelled;
  }
  return stats;
}

}  // namespace me
