#include "marsupial_explorer/planning/floor_along_path.h"

#include "marsupial_explorer/common/config_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace me {

void FloorEndConfig::validate() const {
  check(step_m, GT, 0.0, "step_m");
  check(max_gap_m, GE, 0.0, "max_gap_m");
  check(max_drop_m, GE, 0.0, "max_drop_m");
}

double floorEndAlong(const Path3d& path, const TerrainMap& terrain, const FloorEndConfig& config) {
  config.validate();
  constexpr double kNone = std::numeric_limits<double>::infinity();
  std::optional<double> last_height;  // of the last known sample
  std::optional<double> gap_start;    // path length where the current unknown stretch began
  double s0 = 0.0;                    // path length at the current segment's start
  const auto sample = [&](const Vec3d& p, double s) -> std::optional<double> {
    const std::optional<double> h = terrain.groundHeight(p.x(), p.y(), p.z());
    if (!h) {
      if (!last_height) return std::nullopt;  // not yet on seen floor
      if (!gap_start) gap_start = s;
      if (s - *gap_start > config.max_gap_m) return *gap_start;
      return std::nullopt;
    }
    if (last_height && *last_height - *h > config.max_drop_m) return gap_start ? *gap_start : s;
    last_height = h;
    gap_start.reset();
    return std::nullopt;
  };
  for (std::size_t k = 0; k < path.size(); ++k) {
    if (!path[k].allFinite()) return s0;
    if (k == 0) {
      if (const auto end = sample(path[0], 0.0)) return *end;
      continue;
    }
    const Vec3d a = path[k - 1], b = path[k];
    const double len = (b - a).norm();
    const int pieces = std::max(1, static_cast<int>(std::ceil(len / config.step_m)));
    for (int i = 1; i <= pieces; ++i) {
      const double t = static_cast<double>(i) / pieces;
      if (const auto end = sample(a + (b - a) * t, s0 + len * t)) return *end;
    }
    s0 += len;
  }
  return gap_start ? *gap_start : kNone;  // a stretch of unknown floor runs to the path's end
}

}  // namespace me
