#include "marsupial_explorer/planning/tsdf_volumetric_map.h"

#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/polygon_raster.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace me {

void TsdfVolumetricMap::Config::validate() const {
  queries.validate();
  frustum.validate();
  check(band_below_m, GT, band_above_m, "band_below_m");
  check(revision_cell_m, GT, 0.0, "revision_cell_m");
  check(surface_search_m, GT, 0.0, "surface_search_m");
  check(max_memo_entries, GT, std::size_t{0}, "max_memo_entries");
}

bool TsdfVolumetricMap::Key::operator==(const Key& o) const {
  return std::memcmp(values.data(), o.values.data(), sizeof(double) * values.size()) == 0;
}

std::size_t TsdfVolumetricMap::KeyHash::operator()(const Key& k) const noexcept {
  std::uint64_t h = 1469598103934665603ull;
  for (double v : k.values) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    h = (h ^ bits) * 1099511628211ull;
    h ^= h >> 29;
  }
  return static_cast<std::size_t>(h);
}

TsdfVolumetricMap::TsdfVolumetricMap(const Layer& layer, const Config& config)
    : layer_(layer),
      config_((config.validate(), config)),
      queries_(std::in_place, layer, config.queries),
      directions_S_(MapQueries::frustumDirections(config.frustum)) {
  snapshotStates();
}

FrustumCounts TsdfVolumetricMap::frustumCounts(const Transform& T_W_S) const {
  if (!config_.memoize) return queries_->frustum(T_W_S, config_.frustum, directions_S_);
  Key key;
  const Eigen::Matrix4d& m = T_W_S.matrix();
  for (int i = 0; i < 12; ++i) key.values[i] = m(i % 3, i / 3);  // R (column-major), then t
  {
    const std::lock_guard<std::mutex> lock(memo_mutex_);
    const auto it = frustum_memo_.find(key);
    if (it != frustum_memo_.end()) {
      ++stats_.frustum_hits;
      return it->second.counts;
    }
  }
  FrustumEntry e;
  e.counts = queries_->frustum(T_W_S, config_.frustum, directions_S_);
  e.origin = T_W_S.translation();
  e.rotation = T_W_S.linear();
  const std::lock_guard<std::mutex> lock(memo_mutex_);
  ++stats_.frustum_misses;
  const auto old = invalidated_frusta_.find(key);
  if (old != invalidated_frusta_.end()) {
    stats_.frusta_recomputed_same += old->second == e.counts;
    invalidated_frusta_.erase(old);
  }
  if (frustum_memo_.size() >= config_.max_memo_entries) frustum_memo_.clear();
  frustum_memo_.emplace(key, e);
  return e.counts;
}

FootprintStats TsdfVolumetricMap::semanticFootprint(const PlanarPose& pose, double length_m,
                                                    double width_m) const {
  if (!pose.position.allFinite() || !std::isfinite(pose.yaw)) return FootprintStats{};
  const auto corners =
      footprintRectangle(pose.position.x(), pose.position.y(), pose.yaw, length_m, width_m);
  const Polygon2d polygon(corners.begin(), corners.end());
  const double z = pose.position.z();
  return queries_->footprint(polygon, z - config_.band_below_m, z - config_.band_above_m);
}

bool TsdfVolumetricMap::edgeInCollision(const Vec3d& a, const Vec3d& b, double radius_m) const {
  if (!config_.memoize) return queries_->edgeInCollision(a, b, radius_m);
  Key key;
  for (int i = 0; i < 3; ++i) {
    key.values[i] = a[i];
    key.values[3 + i] = b[i];
  }
  key.values[6] = radius_m;
  {
    const std::lock_guard<std::mutex> lock(memo_mutex_);
    const auto it = collision_memo_.find(key);
    if (it != collision_memo_.end()) {
      ++stats_.collision_hits;
      return it->second.collision;
    }
  }
  // The check reads the voxels of the capsule's bounding box; one voxel more on each side covers
  // any rounding difference.
  const double vs = layer_.voxelSize();
  const Vec3i g_lo = layer_.voxelIndex(a.cwiseMin(b).array() - radius_m - vs);
  const Vec3i g_hi = layer_.voxelIndex(a.cwiseMax(b).array() + radius_m + vs);
  CollisionEntry e;
  // Every voxel centre within radius of the segment lies in the radius-grown box of one of its
  // pieces: when each piece's box is free, so is the capsule (tighter than one box when diagonal).
  const double piece_m = 0.5;
  const int pieces = std::max(1, static_cast<int>(std::ceil((b - a).norm() / piece_m)));
  bool passable = true;
  for (int k = 0; passable && k < pieces; ++k) {
    const Vec3d p0 = a + (b - a) * (static_cast<double>(k) / pieces);
    const Vec3d p1 = k + 1 == pieces ? b : a + (b - a) * (static_cast<double>(k + 1) / pieces);
    passable = boxPassable(layer_.voxelIndex(p0.cwiseMin(p1).array() - radius_m - vs),
                           layer_.voxelIndex(p0.cwiseMax(p1).array() + radius_m + vs));
  }
  e.collision = !passable && queries_->edgeInCollision(a, b, radius_m);
  e.block_lo = layer_.blockOfVoxel(g_lo);
  e.block_hi = layer_.blockOfVoxel(g_hi);
  const std::lock_guard<std::mutex> lock(memo_mutex_);
  ++stats_.collision_misses;
  stats_.collision_box_passes += passable;
  if (collision_memo_.size() >= config_.max_memo_entries) collision_memo_.clear();
  collision_memo_.emplace(key, e);
  return e.collision;
}

bool TsdfVolumetricMap::boxPassable(const Vec3i& g_lo, const Vec3i& g_hi) const {
  const int n = layer_.voxelsPerSide();
  const bool unknown_ok = !config_.queries.unknown_is_occupied;
  const Vec3i b_lo = layer_.blockOfVoxel(g_lo), b_hi = layer_.blockOfVoxel(g_hi);
  for (int bz = b_lo.z(); bz <= b_hi.z(); ++bz) {
    for (int by = b_lo.y(); by <= b_hi.y(); ++by) {
      for (int bx = b_lo.x(); bx <= b_hi.x(); ++bx) {
        const Vec3i b(bx, by, bz);
        const auto it = block_states_.find(b);
        if (it == block_states_.end()) {  // all unknown
          if (!unknown_ok) return false;
          continue;
        }
        const StateBits& bits = it->second;
        // The box within this block, in voxel coordinates of the block.
        const Vec3i lo = (g_lo - b * n).cwiseMax(Vec3i::Zero());
        const Vec3i hi = (g_hi - b * n).cwiseMin(Vec3i::Constant(n - 1));
        // A row of n voxels (x) is 2n bits inside one word; 01 = free, 00 = unknown, 10 = occupied.
        const int width = hi.x() - lo.x() + 1;
        const std::uint64_t field_mask =
            (width >= 32 ? ~std::uint64_t{0} : ((std::uint64_t{1} << (2 * width)) - 1))
            << (2 * lo.x());
        const std::uint64_t free_pattern = 0x5555555555555555ull & field_mask;
        const std::uint64_t occupied_bits = 0xAAAAAAAAAAAAAAAAull & field_mask;
        for (int z = lo.z(); z <= hi.z(); ++z) {
          for (int y = lo.y(); y <= hi.y(); ++y) {
            const std::size_t bit = 2 * static_cast<std::size_t>(n * y + n * n * z);
            const std::uint64_t row = bits[bit / 64] >> (bit % 64);
            const bool ok =
                unknown_ok ? (row & occupied_bits) == 0 : (row & field_mask) == free_pattern;
            if (!ok) return false;
          }
        }
      }
    }
  }
  return true;
}

bool TsdfVolumetricMap::isFree(const Vec3d& p, double radius_m) const {
  return p.allFinite() && !edgeInCollision(p, p, radius_m);
}

bool TsdfVolumetricMap::isSegmentFree(const Vec3d& a, const Vec3d& b, double radius_m) const {
  return a.allFinite() && b.allFinite() && !edgeInCollision(a, b, radius_m);
}

std::optional<double> TsdfVolumetricMap::surfaceHeight(double x, double y, double z_hint) const {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z_hint)) return std::nullopt;
  const double vs = layer_.voxelSize();
  const Vec3i top = layer_.voxelIndex(Vec3d(x, y, z_hint));
  const int steps = static_cast<int>(std::ceil(config_.surface_search_m / vs));
  bool free_above = false;
  for (int k = 0; k <= steps; ++k) {
    const Vec3i g(top.x(), top.y(), top.z() - k);
    const VoxelState state = queries_->state(layer_.voxel(g));
    if (state == VoxelState::kOccupied && free_above) return (g.z() + 1) * vs;
    free_above = state == VoxelState::kFree;
  }
  return std::nullopt;
}

std::optional<ColumnRun> TsdfVolumetricMap::columnAbove(const Vec3d& p, double z_top_m,
                                                        double max_gap_m) const {
  if (!p.allFinite() || !std::isfinite(z_top_m) || !(max_gap_m >= 0.0)) return std::nullopt;
  const double vs = layer_.voxelSize();
  const Vec3i start = layer_.voxelIndex(p);
  if (queries_->state(layer_.voxel(start)) != VoxelState::kFree) return std::nullopt;
  const double top = std::min(z_top_m, p.z() + 20.0);
  const int max_gap = static_cast<int>(std::floor(max_gap_m / vs + 1e-9));
  ColumnRun run;
  run.free_top_m = (start.z() + 1) * vs;
  int gap = 0;
  for (Vec3i g = start + Vec3i(0, 0, 1); g.z() * vs < top; ++g.z()) {
    const VoxelState state = queries_->state(layer_.voxel(g));
    if (state == VoxelState::kOccupied) {
      run.ceiling_m = g.z() * vs;
      break;
    }
    if (state == VoxelState::kUnknown) {
      if (++gap > max_gap) break;
      continue;
    }
    gap = 0;
    run.free_top_m = (g.z() + 1) * vs;
  }
  return run;
}

Vec3i TsdfVolumetricMap::regionOf(const Vec3d& p) const {
  return (p.array() / config_.revision_cell_m).floor().cast<int>();
}

std::uint64_t TsdfVolumetricMap::revision(const Vec3d& center, double radius_m) const {
  const Vec3i lo = regionOf(center.array() - radius_m);
  const Vec3i hi = regionOf(center.array() + radius_m);
  std::uint64_t latest = epoch_;
  if (region_revisions_.empty()) return latest;
  for (int x = lo.x(); x <= hi.x(); ++x) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int z = lo.z(); z <= hi.z(); ++z) {
        const auto it = region_revisions_.find(Vec3i(x, y, z));
        if (it != region_revisions_.end()) latest = std::max(latest, it->second);
      }
    }
  }
  return latest;
}

namespace {
/// The states (2 bits each, as MapQueries::state classifies them) of voxels [begin, end) of a
/// block, which lie in one 64-bit word; branch-free.
inline std::uint64_t stateWord(const TsdfVoxel* v, std::size_t begin, std::size_t end,
                               float occupied_distance_m, float min_weight) {
  std::uint64_t word = 0;
  for (std::size_t i = begin; i < end; ++i) {
    const std::uint64_t known = v[i].weight >= min_weight;
    const std::uint64_t occupied = v[i].distance < occupied_distance_m;
    word |= (known + (known & occupied)) << (2 * (i - begin));
  }
  return word;
}
}  // namespace

TsdfVolumetricMap::StateBits TsdfVolumetricMap::stateBits(const Vec3i& index) const {
  const Block* block = layer_.block(index);
  if (block == nullptr) return {};  // all unknown
  const std::size_t n = block->voxelCount();
  StateBits bits((2 * n + 63) / 64, 0);
  std::uint64_t any_known = 0;
  const TsdfVoxel* v = block->data();
  const float occupied_m = occupiedDistance(), min_weight = config_.queries.state.min_weight;
  for (std::size_t w = 0; w < bits.size(); ++w) {
    const std::uint64_t word =
        stateWord(v, 32 * w, std::min(n, 32 * (w + 1)), occupied_m, min_weight);
    bits[w] = word;
    any_known |= word;
  }
  if (any_known == 0) bits.clear();  // the same as an absent block
  return bits;
}

bool TsdfVolumetricMap::updateStates(const Vec3i& index) {
  const auto it = block_states_.find(index);
  const Block* block = layer_.block(index);
  if (block == nullptr) {  // all unknown now
    if (it == block_states_.end()) return false;
    block_states_.erase(it);
    return true;
  }
  if (it == block_states_.end()) {
    StateBits bits = stateBits(index);
    if (bits.empty()) return false;
    block_states_.emplace(index, std::move(bits));
    return true;
  }
  // Word by word against the stored states; the rest is only computed once a word differs.
  StateBits& stored = it->second;
  const std::size_t n = block->voxelCount();
  const TsdfVoxel* v = block->data();
  const float occupied_m = occupiedDistance(), min_weight = config_.queries.state.min_weight;
  for (std::size_t w = 0; w < stored.size(); ++w) {
    if (stateWord(v, 32 * w, std::min(n, 32 * (w + 1)), occupied_m, min_weight) != stored[w]) {
      StateBits bits = stateBits(index);
      if (bits.empty()) {
        block_states_.erase(it);
      } else {
        stored = std::move(bits);
      }
      return true;
    }
  }
  return false;
}

float TsdfVolumetricMap::occupiedDistance() const {
  // The same expression as MapQueries' threshold.
  return config_.queries.state.occupied_distance_voxels * static_cast<float>(layer_.voxelSize());
}

void TsdfVolumetricMap::snapshotStates() {
  block_states_.clear();
  if (!config_.memoize) return;
  for (const auto& kv : layer_.blocks()) {
    StateBits bits = stateBits(kv.first);
    if (!bits.empty()) block_states_.emplace(kv.first, std::move(bits));
  }
}

bool TsdfVolumetricMap::frustumMayTouch(const FrustumEntry& e, const Vec3i& block) const {
  const double block_m = layer_.blockSize();
  // The block's bounding sphere, a little larger for the rounding of sample positions.
  const Vec3d c = (block.cast<double>().array() + 0.5) * block_m;
  const double rho = 0.5 * std::sqrt(3.0) * block_m + 0.01 * layer_.voxelSize();
  const Vec3d v = c - e.origin;
  const double dist = v.norm();
  if (dist - rho > config_.frustum.max_range_m) return false;
  if (dist <= rho) return true;
  const Vec3d q = e.rotation.transpose() * v;  // sensor frame: x forward, y left, z up
  const double alpha = std::asin(rho / dist);  // angular radius of the sphere
  const double half_v = 0.5 * config_.frustum.vertical_fov_rad;
  const double half_h = 0.5 * config_.frustum.horizontal_fov_rad;
  const double el = std::asin(std::clamp(q.z() / dist, -1.0, 1.0));
  if (std::abs(el) > half_v + alpha) return false;
  // Two directions at most alpha apart, both with |elevation| <= E, differ in azimuth by at most
  // 2·asin(sin(alpha/2) / cos E) (chord >= 2·cos E·sin(Δaz/2)).
  const double cos_e = std::cos(std::max(half_v, std::abs(el)));
  const double s = std::sin(0.5 * alpha) / std::max(cos_e, 1e-12);
  if (s >= 1.0) return true;
  const double az = std::atan2(q.y(), q.x());
  return std::abs(az) - half_h <= 2.0 * std::asin(s) + 1e-9;
}

void TsdfVolumetricMap::dropDependents(const std::vector<Vec3i>& changed) {
  const std::lock_guard<std::mutex> lock(memo_mutex_);
  invalidated_frusta_.clear();
  if (changed.empty()) return;
  Vec3i lo = changed.front(), hi = changed.front();
  for (const Vec3i& b : changed) {
    lo = lo.cwiseMin(b);
    hi = hi.cwiseMax(b);
  }
  for (auto it = collision_memo_.begin(); it != collision_memo_.end();) {
    const CollisionEntry& e = it->second;
    bool hit = false;
    if ((e.block_lo.array() <= hi.array()).all() && (lo.array() <= e.block_hi.array()).all()) {
      for (const Vec3i& b : changed) {
        if ((e.block_lo.array() <= b.array()).all() && (b.array() <= e.block_hi.array()).all()) {
          hit = true;
          break;
        }
      }
    }
    if (hit) {
      ++stats_.collisions_invalidated;
      it = collision_memo_.erase(it);
    } else {
      ++it;
    }
  }
  for (auto it = frustum_memo_.begin(); it != frustum_memo_.end();) {
    bool hit = false;
    for (const Vec3i& b : changed) {
      if (frustumMayTouch(it->second, b)) {
        hit = true;
        break;
      }
    }
    if (hit) {
      ++stats_.frusta_invalidated;
      invalidated_frusta_.emplace(it->first, it->second.counts);
      it = frustum_memo_.erase(it);
    } else {
      ++it;
    }
  }
}

void TsdfVolumetricMap::markChanged(const std::vector<Vec3i>& block_indices) {
  const double block_m = layer_.blockSize();
  ++tick_;
  std::vector<Vec3i> state_changed;
  for (const Vec3i& b : block_indices) {
    // A block may straddle regions: count it in each its box touches.
    const Vec3d lo = b.cast<double>() * block_m;
    const Vec3i r0 = regionOf(lo), r1 = regionOf(lo.array() + block_m * (1.0 - 1e-9));
    for (int x = r0.x(); x <= r1.x(); ++x) {
      for (int y = r0.y(); y <= r1.y(); ++y) {
        for (int z = r0.z(); z <= r1.z(); ++z) region_revisions_[Vec3i(x, y, z)] = tick_;
      }
    }
    if (!config_.memoize) continue;
    if (!updateStates(b)) continue;
    state_changed.push_back(b);
  }
  stats_.blocks_marked += block_indices.size();
  stats_.blocks_state_changed += state_changed.size();
  dropDependents(state_changed);
}

void TsdfVolumetricMap::markAllChanged() {
  epoch_ = ++tick_;
  region_revisions_.clear();
  queries_.emplace(layer_, config_.queries);
  {
    const std::lock_guard<std::mutex> lock(memo_mutex_);
    frustum_memo_.clear();
    collision_memo_.clear();
    invalidated_frusta_.clear();
  }
  snapshotStates();
}

TsdfVolumetricMap::MemoStats TsdfVolumetricMap::memoStats() const {
  const std::lock_guard<std::mutex> lock(memo_mutex_);
  return stats_;
}

}  // namespace me
