#include "marsupial_explorer/planning/zone_placement.h"

#include "marsupial_explorer/common/config_check.h"

namespace me {

void ZonePlacementConfig::validate() const {
  check(setback_m, GE, 0.0, "zone_setback_m");
  checkInRange(max_unknown, 0.0, 1.0, "zone_max_unknown");
}

std::size_t barrierIndex(const EvaluatedPath& p) {
  if (p.confidence.penalized && p.confidence.first_critical < p.node_ids.size()) {
    return p.confidence.first_critical;
  }
  return p.floor_barrier < p.node_ids.size() ? p.floor_barrier : EvaluatedPath::kNoNode;
}

bool mappedEnough(const EvaluatedPath& p, std::size_t k, double max_unknown) {
  if (k >= p.terrain_unknown_fraction.size()) return true;
  const double unknown = p.terrain_unknown_fraction[k];
  return unknown < 1.0 && unknown <= max_unknown;
}

namespace {
// The last node before `barrier` with config.setback_m of path before it, within p's drivable
// length and, if `mapped`, on mapped terrain; else the root.
std::size_t lastBeforeBarrier(const EvaluatedPath& p, std::size_t barrier,
                              const ZonePlacementConfig& config, bool mapped) {
  if (barrier == 0) return 0;
  std::size_t zone = barrier - 1;
  double before = segmentLength(p, zone);  // path from the zone node to the barrier
  double to_zone = lengthTo(p, zone);
  while (zone > 0 && ((mapped && !mappedEnough(p, zone, config.max_unknown)) ||
                      before < config.setback_m || !(to_zone <= p.drivable_m))) {
    --zone;
    before += segmentLength(p, zone);
    to_zone -= segmentLength(p, zone);
  }
  return zone;
}
}  // namespace

std::size_t lastMappedBeforeBarrier(const EvaluatedPath& p, std::size_t barrier,
                                    const ZonePlacementConfig& config) {
  return lastBeforeBarrier(p, barrier, config, true);
}

std::size_t nearestDrivableBeforeBarrier(const EvaluatedPath& p, std::size_t barrier,
                                         const ZonePlacementConfig& config) {
  return lastBeforeBarrier(p, barrier, config, false);
}

}  // namespace me
