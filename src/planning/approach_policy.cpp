#include "marsupial_explorer/planning/approach_policy.h"

#include "marsupial_explorer/common/config_check.h"

namespace me {

void ApproachPolicyConfig::validate() const { check(min_m, GE, 0.0, "approach_min_m"); }

bool barrierObserved(const EvaluatedPath& p, std::size_t barrier) {
  if (barrier == p.floor_barrier && p.floor_end.observed()) return true;
  if (barrier == p.overhead_barrier) return true;  // observed in the volumetric map
  if (p.confidence.penalized && barrier == p.confidence.first_critical) {
    return barrier >= p.terrain_unknown_fraction.size() ||
           p.terrain_unknown_fraction[barrier] < 1.0;
  }
  return false;  // the floor ends on unobserved floor
}

bool mustApproach(const EvaluatedPath& p, std::size_t barrier, const ZonePlacementConfig& zone,
                  const ApproachPolicyConfig& config) {
  return config.unobserved && !barrierObserved(p, barrier) &&
         lengthTo(p, nearestDrivableBeforeBarrier(p, barrier, zone)) >= config.min_m;
}

std::optional<std::size_t> approachEnd(const EvaluatedPath& p, const ApproachPolicyConfig& config,
                                       const ZonePlacementConfig& zone) {
  if (!p.confidence.penalized || p.confidence.first_critical >= p.node_ids.size()) {
    return std::nullopt;
  }
  if (!mustApproach(p, p.confidence.first_critical, zone, config)) return std::nullopt;
  return nearestDrivableBeforeBarrier(p, p.confidence.first_critical, zone);
}

bool noNearerLook(const EvaluatedPath& p, std::size_t end, const ApproachPolicyConfig& config) {
  return end < p.node_ids.size() && lengthTo(p, end - 1) < config.min_m;
}

}  // namespace me
