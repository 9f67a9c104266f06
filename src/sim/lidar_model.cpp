#include "marsupial_explorer/sim/lidar_model.h"

#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/sim/world_builder.h"

#include <algorithm>
#include <cmath>

namespace me {

std::size_t LidarScan::validCount() const {
  return static_cast<std::size_t>(std::count_if(
      points.begin(), points.end(), [](const LidarPoint& p) { return std::isfinite(p.x); }));
}

void LidarModel::Config::validate() const {
  check(beams, GE, 1, "beams");
  check(columns, GE, 1, "columns");
  checkInRange(vertical_fov_deg, 0.0, 179.9, "vertical_fov_deg");
  checkInRange(vertical_center_deg, -90.0, 90.0, "vertical_center_deg");
  check(min_range_m, GE, 0.0, "min_range_m");
  check(max_range_m, GT, min_range_m, "max_range_m");
  check(range_noise_m, GE, 0.0, "range_noise_m");
  checkInRange(dropout_probability, 0.0, 1.0, "dropout_probability");
  check(scan_period_s, GT, 0.0, "scan_period_s");
}

LidarModel::LidarModel(const Config& config) : config_(config) {
  config_.validate();
  const double deg = M_PI / 180.0;
  dirs_S_.resize(static_cast<std::size_t>(config_.beams) * config_.columns);
  for (int r = 0; r < config_.beams; ++r) {
    const double frac = config_.beams == 1 ? 0.5 : static_cast<double>(r) / (config_.beams - 1);
    const double elevation =
        (config_.vertical_center_deg + config_.vertical_fov_deg * (0.5 - frac)) * deg;
    for (int c = 0; c < config_.columns; ++c) {
      const double azimuth = M_PI - 2.0 * M_PI * c / config_.columns;
      dirs_S_[r * config_.columns + c] =
          Vec3d(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                std::sin(elevation));
    }
  }
}

LidarScan LidarModel::scan(const World& world, const Transform& T_W_S, std::uint64_t seed) const {
  const Config& c = config_;
  LidarScan s;
  s.height = c.beams;
  s.width = c.columns;
  s.points.resize(dirs_S_.size());
  s.terrain_class.assign(dirs_S_.size(), kNoTerrainClass);
  SplitMix64 rng(seed * 0x9E3779B97F4A7C15ull + 0x1234567ull);
  const Mat3d R = T_W_S.linear();
  const Vec3d o = T_W_S.translation();
  // Rays reaching past max range plus 4 sigma could still return inside it after noise.
  const double cast_range = c.max_range_m + 4.0 * c.range_noise_m;
  for (int col = 0; col < c.columns; ++col) {
    const auto t_ns = static_cast<std::uint32_t>(
        std::llround(c.scan_period_s * 1e9 * col / static_cast<double>(c.columns)));
    for (int row = 0; row < c.beams; ++row) {
      const std::size_t k = static_cast<std::size_t>(row) * c.columns + col;
      LidarPoint& p = s.points[k];
      p.ring = static_cast<std::uint16_t>(row);
      p.t_ns = t_ns;
      const std::uint64_t draw = rng.next();  // one draw per beam keeps streams aligned
      const Vec3d& d_S = dirs_S_[k];
      const auto hit = world.raycast(o, R * d_S, cast_range);
      if (!hit) continue;
      const MaterialInfo& mat = materialInfo(hit->material);
      const double u = static_cast<double>(draw >> 11) * 0x1.0p-53;
      if (u < c.dropout_probability * mat.dropout_factor) continue;
      const double range = hit->distance_m + c.range_noise_m * rng.approxNormal();
      if (range < c.min_range_m || range > c.max_range_m) continue;
      const double cos_inc = std::max(0.05, -hit->normal_W.dot(R * d_S));
      p.x = static_cast<float>(d_S.x() * range);
      p.y = static_cast<float>(d_S.y() * range);
      p.z = static_cast<float>(d_S.z() * range);
      p.intensity = static_cast<float>(255.0 * mat.reflectivity * cos_inc);
      s.terrain_class[k] = static_cast<std::uint8_t>(hit->terrain_class);
    }
  }
  return s;
}

std::vector<double> LidarModel::trueRanges(const World& world, const Transform& T_W_S) const {
  std::vector<double> out(dirs_S_.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t k = 0; k < dirs_S_.size(); ++k) {
    const auto hit =
        world.raycast(T_W_S.translation(), T_W_S.linear() * dirs_S_[k], config_.max_range_m);
    if (hit && hit->distance_m >= config_.min_range_m) out[k] = hit->distance_m;
  }
  return out;
}

}  // namespace me
