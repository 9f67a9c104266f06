#include "marsupial_explorer/planning/confidence.h"

#include "marsupial_explorer/common/config_check.h"

#include <cmath>

namespace me {

void ConfidenceConfig::validate() const {
  check(w_g, GE, 0.0, "w_g");
  check(w_s, GE, 0.0, "w_s");
  check(w_v, GE, 0.0, "w_v");
  checkInRange(c_crit, 0.0, 1.0, "c_crit");
  check(lambda, GE, 0.0, "lambda");
  checkInRange(unknown_geometric, 0.0, 1.0, "unknown_geometric");
  checkInRange(unknown_semantic, 0.0, 1.0, "unknown_semantic");
}

ConfidenceEvaluator::ConfidenceEvaluator(const ConfidenceConfig& config) : config_(config) {
  config_.validate();
}

double ConfidenceEvaluator::nodeConfidence(double trav_geometric, double trav_semantic,
                                           double gain) const {
  const double tg = std::isfinite(trav_geometric) ? trav_geometric : config_.unknown_geometric;
  const double ts = std::isfinite(trav_semantic) ? trav_semantic : config_.unknown_semantic;
  const double phi = std::isfinite(gain) ? gain : 0.0;
  const double x = config_.w_g * tg + config_.w_s * ts + config_.w_v * phi;
  return 1.0 / (1.0 + std::exp(-x));
}

PathConfidence ConfidenceEvaluator::pathConfidence(
    const std::vector<double>& node_confidences) const {
  PathConfidence out;
  if (node_confidences.empty()) return out;
  double sum = 0.0;
  for (std::size_t i = 0; i < node_confidences.size(); ++i) {
    const double c = node_confidences[i];
    sum += c;
    if (!(c > config_.c_crit) && out.first_critical == PathConfidence::kNone) {
      out.first_critical = i;  // NaN counts as critical too
    }
  }
  out.penalized = out.first_critical != PathConfidence::kNone;
  out.mean = sum / static_cast<double>(node_confidences.size());
  out.confidence = out.penalized ? out.mean * std::exp(-config_.lambda) : out.mean;
  return out;
}

}  // namespace me
