// Projective integration: every voxel of the blocks the scan can reach is projected into the range
// image once, so one scan costs O(observed volume) instead of O(points × ray length). Each voxel
// gets the sdf of the ray through its centre, like a per-ray integrator without gaps between rays.
#include "marsupial_explorer/tsdf/tsdf_integrator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace me {

namespace {
constexpr int kTileCols = 8;
constexpr int kTileRows = 4;

/// Sensor-frame positions, ranges and fractional pixel rows / columns of n voxels q + i·e.
void projectRow(int n, float qx, float qy, float qz, float ex, float ey, float ez, float el0,
                float inv_el, float inv_az, float* __restrict px, float* __restrict py,
                float* __restrict pz, float* __restrict r, float* __restrict fr,
                float* __restrict fc) {
  for (int i = 0; i < n; ++i) {
    const float fi = static_cast<float>(i);
    const float x = qx + fi * ex, y = qy + fi * ey, z = qz + fi * ez;
    px[i] = x;
    py[i] = y;
    pz[i] = z;
    const float rxy2 = x * x + y * y;
    r[i] = std::sqrt(rxy2 + z * z);
    fr[i] = (fastAtan2(z, std::sqrt(rxy2)) - el0) * inv_el + 0.5f;
    fc[i] = (fastAtan2(y, x) + 3.14159265f) * inv_az;
  }
}
}  // namespace

/// Per tile of kTileRows × kTileCols pixels: the farthest distance any of its rays updates.
struct ProjectiveTsdfIntegrator::Tiles {
  int cols = 0, rows = 0;
  std::vector<float> reach;  //!< < 0: no ray in the tile
  float max_reach = -1.f;

  Tiles(const RangeImage& image, float trunc) {
    cols = (image.width() + kTileCols - 1) / kTileCols;
    rows = (image.height() + kTileRows - 1) / kTileRows;
    reach.assign(static_cast<std::size_t>(cols) * rows, -1.f);
    for (int r = 0; r < image.height(); ++r) {
      for (int c = 0; c < image.width(); ++c) {
        const std::size_t k = image.idx(r, c);
        if (image.kind(k) == 0) continue;
        const float reach_k =
            image.kind(k) == RangeImage::kHit ? image.range(k) + trunc : image.range(k);
        float& t = reach[static_cast<std::size_t>(r / kTileRows) * cols + c / kTileCols];
        t = std::max(t, reach_k);
      }
    }
    for (float t : reach) max_reach = std::max(max_reach, t);
  }

  /// Largest reach over pixel rows [r0, r1] and columns [c0, c1] (columns wrap around).
  float query(int r0, int r1, int c0, int c1, int width) const {
    float best = -1.f;
    const int tr0 = r0 / kTileRows, tr1 = r1 / kTileRows;
    const int span = c1 - c0 + 1;
    const int ntc = span >= width ? cols : (span + kTileCols - 1) / kTileCols + 1;
    const int tc0 = span >= width ? 0 : ((c0 % width + width) % width) / kTileCols;
    for (int tr = tr0; tr <= tr1; ++tr) {
      for (int i = 0; i < ntc; ++i) {
        best = std::max(best, reach[static_cast<std::size_t>(tr) * cols + (tc0 + i) % cols]);
      }
    }
    return best;
  }
};

TsdfIntegrationStats ProjectiveTsdfIntegrator::integrate(const Transform& T_W_S,
                                                         const RangeImage& image) {
  TsdfIntegrationStats stats;
  stats.points = stats.rays = image.hitCount() + image.clearCount();
  if (stats.rays == 0) return stats;
  const Tiles tiles(image, trunc_);
  packPixels(image, T_W_S.linear().cast<float>());
  const Transform T_S_W = T_W_S.inverse();
  const Vec3d origin_W = T_W_S.translation();
  const RangeImageGeometry& g = image.geometry();

  // Candidate blocks: the box around the sensor and the ray ends, plus the truncation band.
  Vec3d lo = origin_W, hi = origin_W;
  for (std::size_t k = 0; k < static_cast<std::size_t>(image.width()) * image.height(); ++k) {
    if (image.kind(k) == 0) continue;
    const Vec3d p = T_W_S * image.point(k).cast<double>();
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double bs = layer_->blockSize();
  const Vec3i b_lo = ((lo.array() - trunc_) / bs).floor().cast<int>();
  const Vec3i b_hi = ((hi.array() + trunc_) / bs).floor().cast<int>();
  const double rho = 0.5 * std::sqrt(3.0) * bs;
  const float el_lo = g.min_elevation_rad - 0.5f * g.elevationStep();
  const float el_hi = g.max_elevation_rad + 0.5f * g.elevationStep();

  for (int bz = b_lo.z(); bz <= b_hi.z(); ++bz) {
    for (int by = b_lo.y(); by <= b_hi.y(); ++by) {
      for (int bx = b_lo.x(); bx <= b_hi.x(); ++bx) {
        const Vec3d c_S = T_S_W * ((Vec3d(bx, by, bz).array() + 0.5) * bs).matrix();
        const double d = c_S.norm();
        if (d - rho > tiles.max_reach) continue;
        if (d > rho * 1.05) {
          const double alpha = std::asin(rho / d);
          const double el = std::atan2(c_S.z(), std::hypot(c_S.x(), c_S.y()));
          if (el + alpha < el_lo || el - alpha > el_hi) continue;
          const int r0 =
              std::max(0, static_cast<int>(std::floor((el - alpha - el_lo) / g.elevationStep())));
          const int r1 = std::min(
              g.height - 1, static_cast<int>(std::floor((el + alpha - el_lo) / g.elevationStep())));
          const double cos_el = std::cos(std::min(1.5, std::fabs(el) + alpha));
          const double half_az = alpha / cos_el;
          const double az = std::atan2(c_S.y(), c_S.x()) + M_PI;
          int c0 = 0, c1 = g.width - 1;
          if (half_az < M_PI && std::fabs(el) + alpha < 1.5) {
            c0 = static_cast<int>(std::floor((az - half_az) / g.azimuthStep()));
            c1 = static_cast<int>(std::floor((az + half_az) / g.azimuthStep()));
          }
          if (tiles.query(r0, r1, c0, c1, g.width) < d - rho) continue;
        }
        const Vec3i bi(bx, by, bz);
        Block* block = layer_->block(bi);
        const bool existed = block != nullptr;
        const std::size_t updates = integrateBlock(bi, &block, T_S_W, image);
        ++stats.blocks_projected;
        if (block == nullptr) continue;  // new and not updated: never allocated
        stats.blocks_allocated += !existed;
        ++stats.blocks_touched;
        stats.voxel_updates += updates;
        if (updates > 0) block->setChanged(true);
      }
    }
  }
  return stats;
}

void ProjectiveTsdfIntegrator::packPixels(const RangeImage& image, const Eigen::Matrix3f& R_W_S) {
  const std::size_t n = static_cast<std::size_t>(image.width()) * image.height();
  pixels_.assign(n, Pixel());
  directions_W_.assign(n, Vec3f::Zero());
  for (std::size_t k = 0; k < n; ++k) {
    Pixel& px = pixels_[k];
    px.kind = image.kind(k);
    if (px.kind == 0) continue;
    px.range_m = image.range(k);
    directions_W_[k] = R_W_S * (image.point(k) / image.point(k).norm());
    if (px.kind == RangeImage::kHit) {
      px.traversability = image.traversability(k);
      px.weight = weight(px.range_m, 0.f, image.incidenceCos(k));
      if (config_.incidence_correction) {
        px.normal_S = image.normal(k);
        px.plane_offset = px.normal_S.dot(image.point(k));
      }
    } else {
      px.weight = weight(px.range_m, 0.f, 1.f);
    }
  }
}

std::size_t ProjectiveTsdfIntegrator::integrateBlock(const Vec3i& index, Block** block,
                                                     const Transform& T_S_W,
                                                     const RangeImage& image) const {
  constexpr int kMaxN = 16;
  const int n = layer_->voxelsPerSide();
  const double vs = layer_->voxelSize();
  const Vec3d corner_W = index.cast<double>() * (vs * n);
  TsdfVoxel* voxels = *block ? (*block)->data() : nullptr;
  const Vec3f p0 = (T_S_W * (corner_W.array() + 0.5 * vs).matrix()).cast<float>();
  const Eigen::Matrix3f R = (T_S_W.linear() * vs).cast<float>();
  const Eigen::Matrix3f R_W_S = T_S_W.linear().transpose().cast<float>();
  const Vec3f ex = R.col(0), ey = R.col(1), ez = R.col(2);
  const RangeImageGeometry& g = image.geometry();
  const float inv_el = 1.f / g.elevationStep();
  const float inv_az = 1.f / g.azimuthStep();
  const float el0 = g.min_elevation_rad;
  const float height = static_cast<float>(g.height);
  const float dropoff_start = -voxel_size_;
  std::size_t updates = 0, linear = 0;
  float px_[kMaxN], py_[kMaxN], pz_[kMaxN], r_[kMaxN], fr_[kMaxN], fc_[kMaxN];
  for (int z = 0; z < n; ++z) {
    for (int y = 0; y < n; ++y) {
      const Vec3f q = p0 + static_cast<float>(y) * ey + static_cast<float>(z) * ez;
      // Phase 1, branch-free so it vectorises: position, range and pixel coordinates.
      projectRow(n, q.x(), q.y(), q.z(), ex.x(), ex.y(), ex.z(), el0, inv_el, inv_az, px_, py_, pz_,
                 r_, fr_, fc_);
      // Phase 2: the update of each voxel from the pixel its centre projects into.
      for (int x = 0; x < n; ++x, ++linear) {
        const float fr = fr_[x];
        const float r = r_[x];
        const Pixel* pp = nullptr;
        float along = r;  // distance of the voxel centre along the pixel's ray
        if (fr >= 0.f && fr < height) {
          int col = static_cast<int>(fc_[x]);
          col = col >= g.width ? col - g.width : (col < 0 ? col + g.width : col);
          pp = &pixels_[static_cast<std::size_t>(fr) * g.width + col];
          if (pp->kind == 0) pp = nullptr;
        }
        if (pp == nullptr) {
          pp = rayThroughVoxel(Vec3f(px_[x], py_[x], pz_[x]), r, fr, fc_[x], R_W_S, g, &along);
          if (pp == nullptr) continue;
        }
        const Pixel& px = *pp;
        float sdf;
        float w = px.weight;
        if (px.kind == RangeImage::kHit) {
          const bool plane =
              px.normal_S.x() != 0.f || px.normal_S.y() != 0.f || px.normal_S.z() != 0.f;
          sdf = plane ? px_[x] * px.normal_S.x() + py_[x] * px.normal_S.y() +
                            pz_[x] * px.normal_S.z() - px.plane_offset
                      : px.range_m - along;
          if (sdf < -trunc_) continue;
          if (sdf > trunc_) sdf = trunc_;
          if (config_.behind_surface_dropoff && sdf < dropoff_start) {
            w *= (trunc_ + sdf) / (trunc_ - voxel_size_);
          }
        } else {
          if (along > px.range_m) continue;
          sdf = trunc_;
        }
        if (voxels == nullptr) {
          *block = &layer_->allocateBlock(index);
          voxels = (*block)->data();
        }
        updateVoxel(voxels + linear, sdf, w,
                    px.kind == RangeImage::kHit ? px.traversability : kUnknownF);
        ++updates;
      }
    }
  }
  return updates;
}

const ProjectiveTsdfIntegrator::Pixel* ProjectiveTsdfIntegrator::rayThroughVoxel(
    const Vec3f& c_S, float r, float fr, float fc, const Eigen::Matrix3f& R_W_S,
    const RangeImageGeometry& g, float* along) const {
  constexpr int kMaxHalfWindow = 8;  //!< pixels; bounds the search for voxels near the sensor
  const float h = 0.5f * voxel_size_;
  const float rho = 1.7320508f * h;  // circumscribed sphere of the cube
  if (!(r > rho)) return nullptr;    // the sensor sits in or at the voxel
  // The cube's angular radius alpha around its centre's direction, bounded without
  // transcendentals (asin(x) <= 1.1 x for x <= 0.5); the slab test below decides exactly.
  const float sin_alpha = rho / r;
  const float alpha = sin_alpha <= 0.5f ? 1.1f * sin_alpha : std::asin(sin_alpha);
  const float a_r = std::min(alpha / g.elevationStep(), static_cast<float>(kMaxHalfWindow));
  // Most calls are for voxels above or below the field of view.
  if (fr + a_r < 0.f || fr - a_r >= static_cast<float>(g.height)) return nullptr;
  // Azimuth spread 1 / cos of the elevation farthest from the horizon: cos(|el| + alpha).
  const float sin_el = std::fabs(c_S.z()) / r;
  const float cos_el = std::sqrt(std::max(0.f, 1.f - sin_el * sin_el));
  const float cos_a = std::sqrt(std::max(0.f, 1.f - sin_alpha * sin_alpha));
  const float cos_far = std::max(0.1f, cos_el * cos_a - sin_el * sin_alpha);
  const float a_c =
      std::min(alpha / (cos_far * g.azimuthStep()), static_cast<float>(kMaxHalfWindow));
  const int r0 = std::max(0, static_cast<int>(std::floor(fr - a_r)));
  const int r1 = std::min(g.height - 1, static_cast<int>(std::floor(fr + a_r)));
  if (r0 > r1) return nullptr;
  const int c0 = static_cast<int>(std::floor(fc - a_c));
  const int c1 = static_cast<int>(std::floor(fc + a_c));
  const int cc = std::clamp(static_cast<int>(std::floor(fc)), c0, c1);
  // In the cube's (world-aligned) frame the sensor sits at o = -c. A ray d passes within the
  // circumscribed sphere iff d·u >= cos(alpha); then a slab test on the closed cube, with a
  // little slack so that rays along voxel faces count.
  const Vec3f o = -(R_W_S * c_S);
  const Vec3f u = R_W_S * (c_S / r);
  const float hh = h * (1.f + 1e-3f);
  auto crosses = [&](const Vec3f& d) {
    float t_in = 0.f, t_out = std::numeric_limits<float>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (std::fabs(d[a]) < 1e-9f) {
        if (std::fabs(o[a]) > hh) return false;
        continue;
      }
      const float t1 = (-hh - o[a]) / d[a], t2 = (hh - o[a]) / d[a];
      t_in = std::max(t_in, std::min(t1, t2));
      t_out = std::min(t_out, std::max(t1, t2));
      if (t_in > t_out) return false;
    }
    return true;
  };
  const Pixel* best = nullptr;
  float best_dot = -2.f;
  // Per row, walk outward from the centre's column on both sides: d·u falls with the azimuth
  // offset, so the first crossing ray of a side is its nearest, and a side ends once its rays
  // leave the sphere.
  for (int row = r0; row <= r1; ++row) {
    for (int side = 1; side >= -1; side -= 2) {
      for (int c = side > 0 ? cc : cc - 1; c >= c0 && c <= c1; c += side) {
        const std::size_t k =
            static_cast<std::size_t>(row) * g.width + ((c % g.width) + g.width) % g.width;
        if (pixels_[k].kind == 0) continue;
        const Vec3f& d = directions_W_[k];
        const float dot = d.dot(u);
        if (dot < cos_a) {
          if (std::abs(c - cc) > 1) break;
          continue;
        }
        if (!crosses(d)) continue;
        if (dot > best_dot) {
          best_dot = dot;
          best = &pixels_[k];
        }
        break;
      }
    }
  }
  *along = r * best_dot;
  return best;
}

}  // namespace me
