#include "marsupial_explorer/planning/gain_evaluator.h"

#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/transform.h"

#include <cmath>

namespace me {

void GainEvaluatorConfig::validate() const {
  gain.validate();
  check(sensor_height_m, GE, 0.0, "sensor_height_m");
  check(sensor_range_m, GT, 0.0, "sensor_range_m");
  check(cache_cell_m, GT, 0.0, "cache_cell_m");
  check(max_cache_entries, GT, std::size_t{0}, "max_cache_entries");
}

GainEvaluator::GainEvaluator(const GainEvaluatorConfig& config) : config_(config) {
  config_.validate();
}

double GainEvaluator::gain(const Vec3d& p, double yaw, const VolumetricMap& map,
                           double pitch_down) {
  const Vec3d sensor = p + Vec3d(0, 0, config_.sensor_height_m);
  if (pitch_down != 0.0) {
    ++misses_;
    Transform T = makeTransformXyzYaw(sensor.x(), sensor.y(), sensor.z(), yaw);
    T.linear() = T.linear() * Eigen::AngleAxisd(pitch_down, Vec3d::UnitY()).toRotationMatrix();
    return volumetricGain(map.frustumCounts(T), config_.gain);
  }
  if (!config_.use_cache) {
    ++misses_;
    return volumetricGain(
        map.frustumCounts(makeTransformXyzYaw(sensor.x(), sensor.y(), sensor.z(), yaw)),
        config_.gain);
  }
  const Eigen::Vector3i q = (sensor / config_.cache_cell_m).array().round().cast<int>();
  const int yaw_bin = static_cast<int>(std::lround(wrapAngle(yaw) / (M_PI / 8))) & 0xF;
  const std::uint64_t key = (static_cast<std::uint64_t>(q.x() & 0xFFFFF) << 44) |
                            (static_cast<std::uint64_t>(q.y() & 0xFFFFF) << 24) |
                            (static_cast<std::uint64_t>(q.z() & 0xFFFFF) << 4) |
                            static_cast<std::uint64_t>(yaw_bin);
  const std::uint64_t revision = map.revision(sensor, config_.sensor_range_m);
  const auto it = cache_.find(key);
  if (it != cache_.end() && it->second.revision == revision) {
    ++hits_;
    return it->second.gain;
  }
  ++misses_;
  const double phi = volumetricGain(
      map.frustumCounts(makeTransformXyzYaw(sensor.x(), sensor.y(), sensor.z(), yaw)),
      config_.gain);
  if (cache_.size() >= config_.max_cache_entries) cache_.clear();
  cache_[key] = Entry{revision, phi};
  return phi;
}

}  // namespace me
