// Colours for visualising traversability and confidence values in [0, 1]. Pure, thread-safe.
#pragma once

namespace me {

struct Rgb {
  float r = 0.f, g = 0.f, b = 0.f;  //!< each in [0, 1]
};

/// Red (0) → yellow (0.5) → green (1); values are clamped; NaN (unknown) → grey.
Rgb traversabilityColor(float value);

}  // namespace me
