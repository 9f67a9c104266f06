// Φ(n) for graph nodes (paper eq. 5) from the volumetric map's frustum counts, with a cache: a
// node whose frustum region did not change since its last evaluation (same map revision, same
// quantised pose) reuses its gain. Not thread-safe (owns the cache).
#pragma once

#include "marsupial_explorer/planning/map_interfaces.h"
#include "marsupial_explorer/planning/volumetric_gain.h"

#include <cstdint>
#include <unordered_map>

namespace me {

struct GainEvaluatorConfig {
  VolumetricGainConfig gain;
  double sensor_height_m = 0.4;  //!< sensor above the node position [m]
  double sensor_range_m = 10.0;  //!< frustum range: the region whose revision is checked [m]
  double cache_cell_m = 0.1;     //!< node positions are quantised to this for the cache [m]
  std::size_t max_cache_entries = 200000;  //!< the cache is cleared when it grows past this
  bool use_cache = true;  //!< false: every gain is computed afresh (the benchmark's baseline)
  void validate() const;
};

class GainEvaluator {
 public:
  explicit GainEvaluator(const GainEvaluatorConfig& config);

  /// Φ of a sensor at node position `p` (+ sensor height) looking along `yaw`, pitched down by
  /// `pitch_down` [rad] (pitched views are not cached).
  double gain(const Vec3d& p, double yaw, const VolumetricMap& map, double pitch_down = 0.0);
  bool isFrontier(double gain) const { return me::isFrontier(gain, config_.gain); }

  std::uint64_t cacheHits() const { return hits_; }
  std::uint64_t cacheMisses() const { return misses_; }
  void clearCache() { cache_.clear(); }
  const GainEvaluatorConfig& config() const { return config_; }

 private:
  struct Entry {
    std::uint64_t revision;
    double gain;
  };
  GainEvaluatorConfig config_;
  std::unordered_map<std::uint64_t, Entry> cache_;
  std::uint64_t hits_ = 0;
  std::uint64_t misses_ = 0;
};

}  // namespace me
