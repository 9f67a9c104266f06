#include "marsupial_explorer/common/traversability_grid.h"

#include <cmath>
#include <sstream>

namespace me {

void TraversabilityGrid::allocate() {
  const std::size_t n = cellCount();
  for (auto* layer :
       {&elevation, &variance, &slope_rad, &roughness_m, &step_m, &risk, &traversability}) {
    layer->assign(n, kUnknownF);
  }
}

std::string TraversabilityGrid::validate() const {
  std::ostringstream os;
  if (!(geometry.resolution_m > 0.0) || !std::isfinite(geometry.resolution_m)) {
    os << "resolution_m must be positive and finite; ";
  }
  if (geometry.size_x < 0 || geometry.size_y < 0) os << "negative size; ";
  if (!geometry.origin_m.allFinite() || !std::isfinite(origin_z_m)) os << "origin not finite; ";
  const std::size_t n = cellCount();
  const std::pair<const char*, const std::vector<float>*> layers[] = {
      {"elevation", &elevation},          {"variance", &variance}, {"slope_rad", &slope_rad},
      {"roughness_m", &roughness_m},      {"step_m", &step_m},     {"risk", &risk},
      {"traversability", &traversability}};
  for (const auto& [name, layer] : layers) {
    if (layer->size() != n) {
      os << "layer " << name << " has " << layer->size() << " values, expected " << n << "; ";
    }
  }
  return os.str();
}

}  // namespace me
