#include "marsupial_explorer/semantics/traversability_decay.h"

#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/types.h"

#include <cmath>
#include <stdexcept>

namespace me {

float semanticTraversability(float alpha, float theta_rad) {
  if (std::isnan(theta_rad)) return kUnknownF;
  if (alpha <= 0.f) return 0.f;  // α = 0: untraversable whatever the slope (eq. 2 limit)
  return alpha * std::exp(-std::abs(theta_rad) / alpha);  // paper eq. 2
}

void TraversabilityDecay::Config::validate() const {
  checkInRange(alpha_untraversable, 0.0, 1.0, "alpha_untraversable");
  checkInRange(alpha_undesirable, 0.0, 1.0, "alpha_undesirable");
  checkInRange(alpha_rough, 0.0, 1.0, "alpha_rough");
  checkInRange(alpha_optimal, 0.0, 1.0, "alpha_optimal");
}

TraversabilityDecay::TraversabilityDecay(const Config& config) : config_(config) {
  config_.validate();
  alpha_ = {static_cast<float>(config_.alpha_untraversable),
            static_cast<float>(config_.alpha_undesirable), static_cast<float>(config_.alpha_rough),
            static_cast<float>(config_.alpha_optimal)};
}

float TraversabilityDecay::compute(std::uint8_t label, float theta_rad) const {
  if (label >= kNumTerrainClasses) return kUnknownF;
  return semanticTraversability(alpha_[label], theta_rad);
}

void TraversabilityDecay::computeImage(const cv::Mat& labels, const cv::Mat& slope_rad,
                                       cv::Mat* traversability) const {
  if (labels.type() != CV_8UC1 || slope_rad.type() != CV_32FC1) {
    throw std::invalid_argument("TraversabilityDecay: labels must be CV_8UC1, slope CV_32FC1");
  }
  if (labels.size() != slope_rad.size()) {
    throw std::invalid_argument("TraversabilityDecay: labels and slope differ in size");
  }
  traversability->create(labels.size(), CV_32FC1);
  // exp(-θ/α) per class through a small table would not beat std::exp much; keep it direct.
  float inv_alpha[kNumTerrainClasses];
  for (int c = 0; c < kNumTerrainClasses; ++c) inv_alpha[c] = alpha_[c] > 0.f ? 1.f / alpha_[c] : 0;
  for (int r = 0; r < labels.rows; ++r) {
    const std::uint8_t* l = labels.ptr<std::uint8_t>(r);
    const float* s = slope_rad.ptr<float>(r);
    float* t = traversability->ptr<float>(r);
    for (int c = 0; c < labels.cols; ++c) {
      const std::uint8_t k = l[c];
      if (k >= kNumTerrainClasses || std::isnan(s[c])) {
        t[c] = kUnknownF;
      } else if (alpha_[k] <= 0.f) {
        t[c] = 0.f;
      } else {
        t[c] = alpha_[k] * std::exp(-std::abs(s[c]) * inv_alpha[k]);  // paper eq. 2
      }
    }
  }
}

}  // namespace me
