#include "marsupial_explorer/planning/volumetric_gain.h"

#include "marsupial_explorer/common/config_check.h"

#include <cmath>

namespace me {

void VolumetricGainConfig::validate() const {
  check(w_unknown, GE, 0.0, "w_unknown");
  check(w_free, GE, 0.0, "w_free");
  check(w_occupied, GT, 0.0, "w_occupied");
  check(w_unknown + w_free, GT, 0.0, "w_unknown + w_free");
  check(phi_min, GT, -1e9, "phi_min");
}

double volumetricGain(const FrustumCounts& counts, const VolumetricGainConfig& config) {
  const double n = static_cast<double>(counts.total());
  const double u = n > 0 ? counts.unknown / n : 0.0;
  const double f = n > 0 ? counts.free / n : 0.0;
  const double o = n > 0 ? counts.occupied / n : 0.0;
  return std::log((config.w_unknown * std::exp(u) + config.w_free * std::exp(f)) /
                  (config.w_occupied * std::exp(o)));
}

}  // namespace me
