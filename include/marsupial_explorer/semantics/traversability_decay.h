// Semantic traversability decay of the paper, eq. 2: T^s(α, θ) = α·exp(−θ/α), with one α per
// terrain class (α = 0 gives T^s = 0: no division by zero). Immutable, thread-safe.
#pragma once

#include "marsupial_explorer/common/terrain_class.h"

#include <opencv2/core.hpp>

#include <array>

namespace me {

/// Paper eq. 2 for one value; alpha in [0, 1], theta_rad >= 0 (slope against gravity). NaN θ → NaN.
float semanticTraversability(float alpha, float theta_rad);

class TraversabilityDecay {
 public:
  struct Config {
    double alpha_untraversable = 0.0;  //!< α of walls, rubble [-], in [0, 1]
    double alpha_undesirable = 0.2;    //!< α of water, ice [-], in [0, 1]
    double alpha_rough = 0.6;          //!< α of gravel, sand [-], in [0, 1]
    double alpha_optimal = 1.0;        //!< α of asphalt, dirt [-], in [0, 1]
    void validate() const;
  };

  explicit TraversabilityDecay(const Config& config);
  const Config& config() const { return config_; }
  float alpha(TerrainClass c) const { return alpha_[static_cast<int>(c)]; }
  /// T^s of one pixel; NaN for label kNoTerrainClass or a NaN slope.
  float compute(std::uint8_t label, float theta_rad) const;
  /// Per pixel: labels CV_8UC1 (0..3, 255 none), slope CV_32FC1 [rad] → T^s CV_32FC1 (NaN unknown).
  /// Throws std::invalid_argument on a size or type mismatch.
  void computeImage(const cv::Mat& labels, const cv::Mat& slope_rad, cv::Mat* traversability) const;

 private:
  Config config_;
  std::array<float, kNumTerrainClasses> alpha_{};
};

}  // namespace me
