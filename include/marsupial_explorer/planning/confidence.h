// Node confidence C(n) (paper eq. 6) and path confidence Π_C (paper eq. 7). Pure, thread-safe.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

namespace me {

struct ConfidenceConfig {
  // Eq. 6 has no bias, so C(n) > 0.5 for non-negative terms and saturates towards 1: c_crit sits
  // near 1. Calibrated on the simulated worlds (docs/planner_tuning.md): a footprint with T^g = 0
  // (stairs) is critical whatever its T^s and gain (σ(0 + 3·1 + 0.5·1) = 0.971 <= 0.975), while
  // unknown T^g (0.5, beyond the elevation map) on rough T^s = 0.6 is not (σ(2 + 1.8) = 0.978),
  // nor is known flat water (σ(4 + 0.6) = 0.990); unknown T^g on water is (σ(2 + 0.6 + 0.2) =
  // 0.943). w_g > 0.8·w_s + 1 keeps the first two apart for any Φ <= 1.
  double w_g = 4.0;       //!< weight of the geometric traversability T^g_avg (eq. 6)
  double w_s = 3.0;       //!< weight of the semantic traversability T^s_avg (eq. 6)
  double w_v = 0.5;       //!< weight of the volumetric gain Φ(n) (eq. 6)
  double c_crit = 0.975;  //!< C(n) <= c_crit marks a node critical and penalizes its path (eq. 7)
  double lambda = 1.0;    //!< penalty exponent: a penalized path's Π_C is scaled by e^-λ (eq. 7)
  //! T^g used where T^g_avg is unknown (NaN: no elevation cell under the footprint): neither
  //! safe (1) nor fatal (0).
  double unknown_geometric = 0.5;
  //! T^s used where T^s_avg is unknown (NaN: no occupied voxel with semantics under the footprint;
  //! the camera sees far less than the LiDAR). Above unknown_geometric so that a footprint with no
  //! evidence at all (w_g·0.5 + w_s·0.7 = 4.1) stays above logit(C_crit) = 3.66: a barrier needs
  //! evidence (docs/planner_tuning.md).
  double unknown_semantic = 0.7;
  void validate() const;
};

struct PathConfidence {
  double confidence = 0.0;  //!< Π_C
  bool penalized = false;   //!< some node had C(n) <= c_crit
  //! index of the first node with C(n) <= c_crit, or kNone
  std::size_t first_critical = kNone;
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  double mean = 0.0;  //!< mean C(n): Π_C before the penalty
};

class ConfidenceEvaluator {
 public:
  explicit ConfidenceEvaluator(const ConfidenceConfig& config);

  /// C(n) = 1 / (1 + e^-(w_g T^g_avg + w_s T^s_avg + w_v Φ(n))) (eq. 6); NaN T → the configured
  /// unknown value; a non-finite Φ counts as 0 gain.
  double nodeConfidence(double trav_geometric, double trav_semantic, double gain) const;

  /// Π_C = mean C(n), times e^-λ if any C(n) <= c_crit (eq. 7; the paper's Σ_{i=0..k}/k is read
  /// as the mean over the path's k+1 nodes). An empty path has confidence 0, not penalized.
  PathConfidence pathConfidence(const std::vector<double>& node_confidences) const;

  const ConfidenceConfig& config() const { return config_; }

 private:
  ConfidenceConfig config_;
};

}  // namespace me
