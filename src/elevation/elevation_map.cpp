#include "marsupial_explorer/elevation/elevation_map.h"

#include "marsupial_explorer/common/config_check.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace me {

void CellRegion::include(int gx, int gy) {
  if (empty()) {
    *this = {gx, gx + 1, gy, gy + 1};
    return;
  }
  x_begin = std::min(x_begin, gx);
  x_end = std::max(x_end, gx + 1);
  y_begin = std::min(y_begin, gy);
  y_end = std::max(y_end, gy + 1);
}

void CellRegion::include(const CellRegion& o) {
  if (o.empty()) return;
  if (empty()) {
    *this = o;
    return;
  }
  x_begin = std::min(x_begin, o.x_begin);
  x_end = std::max(x_end, o.x_end);
  y_begin = std::min(y_begin, o.y_begin);
  y_end = std::max(y_end, o.y_end);
}

CellRegion CellRegion::dilated(int cells) const {
  if (empty()) return *this;
  return {x_begin - cells, x_end + cells, y_begin - cells, y_end + cells};
}

CellRegion CellRegion::intersected(const CellRegion& o) const {
  CellRegion r{std::max(x_begin, o.x_begin), std::min(x_end, o.x_end), std::max(y_begin, o.y_begin),
               std::min(y_end, o.y_end)};
  return r.empty() ? CellRegion() : r;
}

IntegrationStats& IntegrationStats::operator+=(const IntegrationStats& o) {
  received += o.received;
  fused += o.fused;
  nonfinite += o.nonfinite;
  out_of_range += o.out_of_range;
  outside_band += o.outside_band;
  outside_map += o.outside_map;
  gated += o.gated;
  return *this;
}

GridLayerView viewOf(const TraversabilityGrid& grid, const std::vector<float>& layer) {
  GridLayerView v;
  v.geometry = grid.geometry;
  v.data = layer.data();
  return v;
}

void ElevationMap::Config::validate() const {
  checkInRange(resolution_m, 1e-3, 1.0, "resolution_m");
  check(length_x_m, GE, 3.0 * resolution_m, "length_x_m");
  check(length_y_m, GE, 3.0 * resolution_m, "length_y_m");
  check(length_x_m / resolution_m, LE, 20000.0, "length_x_m");
  check(length_y_m / resolution_m, LE, 20000.0, "length_y_m");
  check(min_range_m, GE, 0.0, "min_range_m");
  check(max_range_m, GT, min_range_m, "max_range_m");
  check(noise_base_m, GT, 0.0, "noise_base_m");
  check(noise_per_range, GE, 0.0, "noise_per_range");
  check(min_variance_m2, GT, 0.0, "min_variance_m2");
  check(mahalanobis_threshold, GT, 0.0, "mahalanobis_threshold");
  check(gated_variance_inflation_m2, GE, 0.0, "gated_variance_inflation_m2");
  check(band_min_m, LT, band_max_m, "band_min_m");
  check(band_max_m, GT, band_min_m, "band_max_m");
}

ElevationMap::ElevationMap(const Config& config) : config_(config) {
  config_.validate();
  size_x_ = static_cast<int>(std::lround(config_.length_x_m / config_.resolution_m));
  size_y_ = static_cast<int>(std::lround(config_.length_y_m / config_.resolution_m));
  inv_resolution_ = 1.0 / config_.resolution_m;
  gx0_ = -size_x_ / 2;
  gy0_ = -size_y_ / 2;
  for (auto& layer : layers_) {
    layer.assign(static_cast<std::size_t>(size_x_) * size_y_, kUnknownF);
  }
}

GridGeometry ElevationMap::geometry() const {
  GridGeometry g;
  g.origin_m = Vec2d(gx0_ * config_.resolution_m, gy0_ * config_.resolution_m);
  g.resolution_m = config_.resolution_m;
  g.size_x = size_x_;
  g.size_y = size_y_;
  return g;
}

int ElevationMap::globalIndex(double coordinate_m) const {
  return static_cast<int>(std::floor(coordinate_m * inv_resolution_));
}

GridLayerView ElevationMap::view(Layer layer) const {
  GridLayerView v;
  v.geometry = geometry();
  v.data = layers_[layer].data();
  v.offset_x = posMod(gx0_, size_x_);
  v.offset_y = posMod(gy0_, size_y_);
  return v;
}

std::size_t ElevationMap::moveTo(const Vec2d& center_m) {
  return moveToOriginCell(globalIndex(center_m.x()) - size_x_ / 2,
                          globalIndex(center_m.y()) - size_y_ / 2);
}

std::size_t ElevationMap::moveToOriginCell(int gx0, int gy0) {
  const int dx = gx0 - gx0_;
  const int dy = gy0 - gy0_;
  std::size_t cleared = 0;
  if (std::abs(dx) >= size_x_ || std::abs(dy) >= size_y_) {
    clear();
    cleared = static_cast<std::size_t>(size_x_) * size_y_;
  } else {
    // Columns (rows) whose global index leaves the map are reused by the ones that enter.
    const int first_x = dx > 0 ? gx0_ : gx0_ + size_x_ + dx;
    for (int g = first_x; g < first_x + std::abs(dx); ++g) clearStorageColumn(g);
    const int first_y = dy > 0 ? gy0_ : gy0_ + size_y_ + dy;
    for (int g = first_y; g < first_y + std::abs(dy); ++g) clearStorageRow(g);
    cleared = static_cast<std::size_t>(std::abs(dx)) * size_y_ +
              static_cast<std::size_t>(std::abs(dy)) * size_x_ -
              static_cast<std::size_t>(std::abs(dx)) * std::abs(dy);
  }
  gx0_ = gx0;
  gy0_ = gy0;
  changed_ = changed_.intersected(region());
  return cleared;
}

void ElevationMap::clear() {
  for (auto& layer : layers_) std::fill(layer.begin(), layer.end(), kUnknownF);
  changed_ = CellRegion();
}

void ElevationMap::clearCell(std::size_t index) {
  for (auto& layer : layers_) layer[index] = kUnknownF;
}

void ElevationMap::clearStorageColumn(int gx) {
  const std::size_t col = static_cast<std::size_t>(posMod(gx, size_x_));
  for (int row = 0; row < size_y_; ++row) clearCell(row * static_cast<std::size_t>(size_x_) + col);
}

void ElevationMap::clearStorageRow(int gy) {
  const std::size_t begin = static_cast<std::size_t>(posMod(gy, size_y_)) * size_x_;
  for (auto& layer : layers_) {
    std::fill(layer.begin() + begin, layer.begin() + begin + size_x_, kUnknownF);
  }
}

// Kalman update of one cell (Fankhauser et al. 2014, eq. 4): h+ = (s_z h + s_h z) / (s_h + s_z),
// s+ = s_h s_z / (s_h + s_z), after a Mahalanobis gate on the innovation.
bool ElevationMap::fuse(const Vec3f& p_M, float variance_m2, IntegrationStats* stats) {
  const int gx = static_cast<int>(std::floor(p_M.x() * inv_resolution_));
  const int gy = static_cast<int>(std::floor(p_M.y() * inv_resolution_));
  if (!inside(gx, gy)) {
    ++stats->outside_map;
    return false;
  }
  const std::size_t i = storageIndex(gx, gy);
  float& h = layers_[kElevation][i];
  float& var = layers_[kVariance][i];
  const float min_var = static_cast<float>(config_.min_variance_m2);
  if (std::isnan(h)) {
    h = p_M.z();
    var = std::max(variance_m2, min_var);
  } else {
    const float innovation = p_M.z() - h;
    const float s = var + variance_m2;
    const float gate = static_cast<float>(config_.mahalanobis_threshold);
    if (innovation * innovation > gate * gate * s) {
      var += static_cast<float>(config_.gated_variance_inflation_m2);
      ++stats->gated;
      return false;
    }
    h += var / s * innovation;
    var = std::max(var * variance_m2 / s, min_var);
  }
  ++stats->fused;
  changed_.include(gx, gy);
  return true;
}

IntegrationStats ElevationMap::integrate(const Vec3f* points_S, std::size_t n,
                                         const Transform& T_M_S, double ground_z_m) {
  IntegrationStats stats;
  stats.received = n;
  const Eigen::Matrix3f R = T_M_S.linear().cast<float>();
  const Vec3f t = T_M_S.translation().cast<float>();
  const float min_r2 = static_cast<float>(config_.min_range_m * config_.min_range_m);
  const float max_r2 = static_cast<float>(config_.max_range_m * config_.max_range_m);
  const float z_lo = static_cast<float>(ground_z_m + config_.band_min_m);
  const float z_hi = static_cast<float>(ground_z_m + config_.band_max_m);
  const bool band = config_.use_height_band;
  const float base = static_cast<float>(config_.noise_base_m);
  const float per_range = static_cast<float>(config_.noise_per_range);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3f& p_S = points_S[k];
    if (!p_S.allFinite()) {
      ++stats.nonfinite;
      continue;
    }
    const float r2 = p_S.squaredNorm();
    if (r2 < min_r2 || r2 > max_r2) {
      ++stats.out_of_range;
      continue;
    }
    const Vec3f p_M = R * p_S + t;
    if (band && (p_M.z() < z_lo || p_M.z() > z_hi)) {
      ++stats.outside_band;
      continue;
    }
    const float sigma = base + per_range * std::sqrt(r2);
    fuse(p_M, sigma * sigma, &stats);
  }
  return stats;
}

IntegrationStats ElevationMap::integrateMapPoints(const Vec3f* points_M, std::size_t n,
                                                  double ground_z_m) {
  IntegrationStats stats;
  stats.received = n;
  const float var = static_cast<float>(config_.noise_base_m * config_.noise_base_m);
  const double z_lo = ground_z_m + config_.band_min_m;
  const double z_hi = ground_z_m + config_.band_max_m;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3f& p = points_M[k];
    if (!p.allFinite()) {
      ++stats.nonfinite;
      continue;
    }
    if (config_.use_height_band && (p.z() < z_lo || p.z() > z_hi)) {
      ++stats.outside_band;
      continue;
    }
    fuse(p, var, &stats);
  }
  return stats;
}

void ElevationMap::setCell(int gx, int gy, float height_m, float variance_m2) {
  if (!inside(gx, gy)) return;
  const std::size_t i = storageIndex(gx, gy);
  layers_[kElevation][i] = height_m;
  layers_[kVariance][i] = variance_m2;
  changed_.include(gx, gy);
}

void ElevationMap::toGrid(TraversabilityGrid* grid) const {
  grid->geometry = geometry();
  grid->origin_z_m = 0.0;
  grid->allocate();
  std::vector<float>* out[kLayerCount] = {&grid->elevation,     &grid->variance, &grid->slope_rad,
                                          &grid->roughness_m,   &grid->step_m,   &grid->risk,
                                          &grid->traversability};
  const int ox = posMod(gx0_, size_x_);
  const int first = size_x_ - ox;  // local cells before the storage wraps
  for (int l = 0; l < kLayerCount; ++l) {
    const float* src = layers_[l].data();
    float* dst = out[l]->data();
    for (int iy = 0; iy < size_y_; ++iy) {
      const float* row = src + static_cast<std::size_t>(posMod(gy0_ + iy, size_y_)) * size_x_;
      float* drow = dst + static_cast<std::size_t>(iy) * size_x_;
      std::memcpy(drow, row + ox, sizeof(float) * first);
      std::memcpy(drow + first, row, sizeof(float) * ox);
    }
  }
}

}  // namespace me
