#include "marsupial_explorer/common/colormap.h"

#include <algorithm>
#include <cmath>

namespace me {

Rgb traversabilityColor(float value) {
  if (!std::isfinite(value)) return {0.5f, 0.5f, 0.5f};
  const float t = std::clamp(value, 0.0f, 1.0f);
  if (t < 0.5f) return {1.0f, 2.0f * t, 0.0f};
  return {2.0f * (1.0f - t), 1.0f, 0.0f};
}

}  // namespace me
