#include "marsupial_explorer/tsdf/range_image.h"

#include "marsupial_explorer/common/config_check.h"

#include <algorithm>
#include <limits>

namespace me {

void RangeImageGeometry::validate() const {
  check(width, GT, 0, "image_width");
  check(height, GT, 0, "image_height");
  check(max_elevation_rad, GE, min_elevation_rad, "max_elevation_rad");
  checkInRange(min_elevation_rad, -1.5708f, 1.5708f, "min_elevation_rad");
  checkInRange(max_elevation_rad, -1.5708f, 1.5708f, "max_elevation_rad");
}

void RangeImage::Config::validate() const {
  check(max_range_m, GT, 0.f, "max_range_m");
  check(min_range_m, GE, 0.f, "min_range_m");
  check(max_range_m, GT, min_range_m, "max_range_m");
  if (allow_clearing) {
    check(clearing_range_m, GT, 0.f, "clearing_range_m");
    check(clearing_range_m, LE, max_range_m, "clearing_range_m");
  }
  check(max_normal_jump_m, GT, 0.f, "max_normal_jump_m");
  checkInRange(min_incidence_cos, 0.01f, 1.f, "min_incidence_cos");
}

RangeImage::RangeImage(const RangeImageGeometry& geometry, const Config& config)
    : geometry_(geometry), config_(config) {
  geometry_.validate();
  config_.validate();
}

RangeImageGeometry RangeImage::fitGeometry(const std::vector<Vec3f>& points_S, int rows, int cols) {
  RangeImageGeometry g;
  g.width = cols;
  g.height = rows;
  float lo = 10.f, hi = -10.f;
  for (const Vec3f& p : points_S) {
    if (!p.allFinite()) continue;
    const float rxy = std::hypot(p.x(), p.y());
    if (rxy == 0.f && p.z() == 0.f) continue;
    const float el = std::atan2(p.z(), rxy);
    lo = std::min(lo, el);
    hi = std::max(hi, el);
  }
  if (lo > hi) lo = hi = 0.f;
  g.min_elevation_rad = lo;
  g.max_elevation_rad = rows > 1 ? hi : lo;
  return g;
}

std::size_t RangeImage::build(const std::vector<Vec3f>& points_S,
                              const std::vector<float>& traversability) {
  const std::size_t n = static_cast<std::size_t>(geometry_.width) * geometry_.height;
  range_.assign(n, kEmpty);
  kind_.assign(n, 0);
  trav_.assign(n, kUnknownF);
  cos_.assign(n, 1.f);
  normal_.assign(n, Vec3f::Zero());
  point_.assign(n, Vec3f::Zero());
  hits_ = clears_ = 0;
  const bool has_trav = traversability.size() == points_S.size();
  std::size_t used = 0;
  for (std::size_t i = 0; i < points_S.size(); ++i) {
    const Vec3f& p = points_S[i];
    if (!p.allFinite()) continue;
    const float r = p.norm();
    if (r < config_.min_range_m || r == 0.f) continue;
    const bool hit = r <= config_.max_range_m;
    if (!hit && !config_.allow_clearing) continue;
    int row, col;
    const float rxy = std::sqrt(p.x() * p.x() + p.y() * p.y());
    if (!geometry_.project(fastAtan2(p.y(), p.x()), fastAtan2(p.z(), rxy), &row, &col)) continue;
    const std::size_t k = idx(row, col);
    ++used;
    if (hit) {
      // The nearest return of the pixel wins; it replaces a clearing ray.
      if (kind_[k] == kHit && range_[k] <= r) continue;
      hits_ += kind_[k] != kHit;
      clears_ -= kind_[k] == kClear;
      kind_[k] = kHit;
      range_[k] = r;
      point_[k] = p;
      trav_[k] = has_trav ? traversability[i] : kUnknownF;
    } else if (kind_[k] == 0) {
      kind_[k] = kClear;
      ++clears_;
      range_[k] = config_.clearing_range_m;
      point_[k] = p * (config_.clearing_range_m / r);
    }
  }
  estimateIncidence();
  if (config_.fill_empty_pixels) fillEmptyPixels();
  return used;
}

void RangeImage::fillEmptyPixels() {
  const int w = geometry_.width, h = geometry_.height;
  std::vector<float> fill(range_.size(), kEmpty);
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      if (kind_[idx(row, col)] != 0) continue;
      float nearest = std::numeric_limits<float>::infinity();
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          if (row + dr < 0 || row + dr >= h) continue;
          const std::size_t k = idx(row + dr, (col + dc + w) % w);
          if (kind_[k] != 0) nearest = std::min(nearest, range_[k]);
        }
      }
      if (std::isfinite(nearest) && nearest - config_.fill_margin_m > config_.min_range_m) {
        fill[idx(row, col)] = nearest - config_.fill_margin_m;
      }
    }
  }
  for (std::size_t k = 0; k < fill.size(); ++k) {
    if (fill[k] == kEmpty) continue;
    kind_[k] = kClear;
    range_[k] = fill[k];
    ++clears_;
    // direction of the pixel centre
    const int row = static_cast<int>(k / w), col = static_cast<int>(k % w);
    const float el = geometry_.min_elevation_rad + row * geometry_.elevationStep();
    const float az = -3.14159265f + (col + 0.5f) * geometry_.azimuthStep();
    point_[k] =
        fill[k] * Vec3f(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  }
}

void RangeImage::estimateIncidence() {
  const int w = geometry_.width, h = geometry_.height;
  // Neighbours on one surface differ in range by up to r·dθ / cos(incidence); more is an edge.
  const float spread = 1.5f * std::max(geometry_.azimuthStep(), geometry_.elevationStep()) /
                       config_.min_incidence_cos;
  auto neighbour = [&](int row, int col, float r) -> const Vec3f* {
    if (row < 0 || row >= h) return nullptr;
    const std::size_t k = idx(row, (col + w) % w);
    const float jump = std::max(config_.max_normal_jump_m, spread * r);
    if (kind_[k] != kHit || std::fabs(range_[k] - r) > jump) return nullptr;
    return &point_[k];
  };
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      const std::size_t k = idx(row, col);
      if (kind_[k] != kHit) continue;
      const Vec3f& p = point_[k];
      const float r = range_[k];
      const Vec3f* l = neighbour(row, col - 1, r);
      const Vec3f* rr = neighbour(row, col + 1, r);
      const Vec3f* d = neighbour(row - 1, col, r);
      const Vec3f* u = neighbour(row + 1, col, r);
      if ((!l && !rr) || (!d && !u)) continue;  // no surface estimate: keep cos = 1
      const Vec3f th = (rr ? *rr : p) - (l ? *l : p);
      const Vec3f tv = (u ? *u : p) - (d ? *d : p);
      const Vec3f nrm = th.cross(tv);
      const float nn = nrm.norm();
      if (!(nn > 0.f)) continue;
      const float dot = nrm.dot(p) / (nn * r);
      cos_[k] = std::max(std::fabs(dot), config_.min_incidence_cos);
      if (std::fabs(dot) >= config_.min_incidence_cos)
        normal_[k] = nrm * ((dot > 0 ? -1.f : 1.f) / nn);
    }
  }
}

}  // namespace me
