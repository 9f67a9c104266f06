#include "marsupial_explorer/tsdf/map_queries.h"

#include "marsupial_explorer/common/config_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace me {

namespace {
/// Voxel lookups through a small direct-mapped cache of block pointers: rays of one query cross
/// the same few hundred blocks many times, and a hash-map lookup costs more than the rest.
class CachedReader {
 public:
  explicit CachedReader(const Layer& layer) : layer_(layer) {
    for (auto& e : entries_) e.index = Vec3i(std::numeric_limits<int>::min(), 0, 0);
  }
  const Block* block(const Vec3i& b) {
    Entry& e = entries_[Vec3iHash()(b) & (kEntries - 1)];
    if (e.index != b) {
      e.index = b;
      e.block = layer_.block(b);
    }
    return e.block;
  }
  const TsdfVoxel* voxel(const Vec3i& g) {
    const Block* b = block(layer_.blockOfVoxel(g));
    return b ? &b->voxel(layer_.linearOfVoxel(g)) : nullptr;
  }

 private:
  static constexpr std::size_t kEntries = 512;
  struct Entry {
    Vec3i index;
    const Block* block = nullptr;
  };
  const Layer& layer_;
  std::array<Entry, kEntries> entries_;
};

/// floor(x) as an int, the same as static_cast<int>(std::floor(x)) for |x| < 2^31.
inline int floorToInt(double x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<double>(i));
}

#if defined(__SSE2__)
/// floorToInt of two doubles, into the two low lanes.
inline __m128i floor2(__m128d p) {
  const __m128i t = _mm_cvttpd_epi32(p);
  const __m128d below = _mm_cmplt_pd(p, _mm_cvtepi32_pd(t));  // all ones where p < trunc(p)
  return _mm_add_epi32(t, _mm_shuffle_epi32(_mm_castpd_si128(below), _MM_SHUFFLE(3, 3, 2, 0)));
}
/// floorToInt(o + k·s) for the four k in k01, k23 (the same IEEE operations as the scalar form).
inline __m128i floor4(double o, double s, __m128d k01, __m128d k23) {
  const __m128d ov = _mm_set1_pd(o), sv = _mm_set1_pd(s);
  const __m128i a = floor2(_mm_add_pd(ov, _mm_mul_pd(k01, sv)));
  return _mm_unpacklo_epi64(a, floor2(_mm_add_pd(ov, _mm_mul_pd(k23, sv))));
}
#endif

/// Walks the frustum rays in chunks of samples: first the block and in-block index of every sample
/// of the chunk (exactly floor(o + k·s) per axis, four samples at a time with SSE2), then their
/// states, looking a block up (in a direct-mapped cache of block voxel pointers) only when it
/// changes.
class FrustumWalker {
 public:
  FrustumWalker(const Layer& layer, float occupied_distance_m, float min_weight)
      : layer_(layer),
        shift_(layer.blockShift()),
        mask_(layer.voxelsPerSide() - 1),
        occupied_distance_m_(occupied_distance_m),
        min_weight_(min_weight) {
    for (auto& e : entries_) e.index = Vec3i(std::numeric_limits<int>::min(), 0, 0);
  }
  void walkRay(const Vec3d& o, const Vec3d& s, int steps) {
    for (int k0 = 1; k0 <= steps; k0 += kChunk) {
      const int m = std::min(kChunk, steps - k0 + 1);
      indices(o, s, k0, m);
      if (classify(m)) return;
    }
  }
  FrustumCounts counts() const {
    FrustumCounts c;
    c.unknown = n_[0];
    c.free = n_[1];
    c.occupied = n_[kOccupied];
    return c;
  }

 private:
  static constexpr int kChunk = 16;  // a multiple of 4
  static constexpr int kOccupied = 2;
  static constexpr std::size_t kEntries = 2048;
  struct Entry {
    Vec3i index;
    const TsdfVoxel* voxels = nullptr;
  };
  int state(const TsdfVoxel* v) const {
    if (!v || !(v->weight >= min_weight_)) return 0;
    return v->distance < occupied_distance_m_ ? kOccupied : 1;
  }
  const TsdfVoxel* blockVoxels(const Vec3i& b) {
    // Indexed by the low bits of each coordinate: no conflicts within a 16 x 16 x 8 block window.
    Entry& e = entries_[(b.x() & 15) | ((b.y() & 15) << 4) | ((b.z() & 7) << 8)];
    if (e.index != b) {
      e.index = b;
      e.voxels = layer_.blockVoxels(b);
    }
    return e.voxels;
  }
  /// Counts the first m samples of the chunk; true when the ray stops (an occupied sample).
  /// Counts in registers (not n_[st]: a store-to-load chain when states repeat).
  bool classify(int m) {
    std::size_t unknown = 0, free = 0;
    bool stop = false;
    for (int i = 0; i < m; ++i) {
      if (bx_[i] != last_.x() || by_[i] != last_.y() || bz_[i] != last_.z()) {
        last_ = Vec3i(bx_[i], by_[i], bz_[i]);
        last_voxels_ = blockVoxels(last_);
      }
      const int st = state(last_voxels_ ? last_voxels_ + lin_[i] : nullptr);
      unknown += st == 0;
      free += st == 1;
      if (st == kOccupied) {
        stop = true;
        break;
      }
    }
    n_[0] += unknown;
    n_[1] += free;
    n_[kOccupied] += stop;
    return stop;
  }
  void indices(const Vec3d& o, const Vec3d& s, int k0, int m);

  const Layer& layer_;
  const int shift_, mask_;
  const float occupied_distance_m_, min_weight_;
  std::size_t n_[3] = {0, 0, 0};
  Vec3i last_{std::numeric_limits<int>::min(), 0, 0};
  const TsdfVoxel* last_voxels_ = nullptr;
  alignas(16) int bx_[kChunk], by_[kChunk], bz_[kChunk], lin_[kChunk];
  std::array<Entry, kEntries> entries_;
};

#if defined(__SSE2__)
void FrustumWalker::indices(const Vec3d& o, const Vec3d& s, int k0, int m) {
  const __m128i sh = _mm_cvtsi32_si128(shift_), sh2 = _mm_cvtsi32_si128(2 * shift_);
  const __m128i mask = _mm_set1_epi32(mask_);
  for (int i = 0; i < m; i += 4) {
    const int k = k0 + i;
    const __m128d k01 = _mm_set_pd(k + 1, k), k23 = _mm_set_pd(k + 3, k + 2);
    const __m128i x = floor4(o.x(), s.x(), k01, k23), y = floor4(o.y(), s.y(), k01, k23),
                  z = floor4(o.z(), s.z(), k01, k23);
    _mm_store_si128(reinterpret_cast<__m128i*>(bx_ + i), _mm_sra_epi32(x, sh));
    _mm_store_si128(reinterpret_cast<__m128i*>(by_ + i), _mm_sra_epi32(y, sh));
    _mm_store_si128(reinterpret_cast<__m128i*>(bz_ + i), _mm_sra_epi32(z, sh));
    const __m128i yz = _mm_add_epi32(_mm_sll_epi32(_mm_and_si128(y, mask), sh),
                                     _mm_sll_epi32(_mm_and_si128(z, mask), sh2));
    _mm_store_si128(reinterpret_cast<__m128i*>(lin_ + i),
                    _mm_add_epi32(_mm_and_si128(x, mask), yz));
  }
}
#else
void FrustumWalker::indices(const Vec3d& o, const Vec3d& s, int k0, int m) {
  for (int i = 0; i < m; ++i) {
    const double k = k0 + i;
    const int x = floorToInt(o.x() + k * s.x()), y = floorToInt(o.y() + k * s.y()),
              z = floorToInt(o.z() + k * s.z());
    bx_[i] = x >> shift_;
    by_[i] = y >> shift_;
    bz_[i] = z >> shift_;
    lin_[i] = (x & mask_) + ((y & mask_) << shift_) + ((z & mask_) << (2 * shift_));
  }
}
#endif
}  // namespace

void FrustumConfig::validate() const {
  checkInRange(horizontal_fov_rad, 1e-3, 2 * M_PI, "horizontal_fov_rad");
  checkInRange(vertical_fov_rad, 1e-3, M_PI - 1e-3, "vertical_fov_rad");
  check(max_range_m, GT, 0.0, "max_range_m");
  check(subsample_m, GT, 0.0, "subsample_m");
}

void MapQueries::Config::validate() const { state.validate(); }

MapQueries::MapQueries(const Layer& layer, const Config& config) : layer_(layer), config_(config) {
  config_.validate();
  occupied_distance_m_ =
      config_.state.occupied_distance_voxels * static_cast<float>(layer_.voxelSize());
}

VoxelState MapQueries::state(const Vec3d& p_W) const { return state(layer_.voxelAt(p_W)); }

float MapQueries::distance(const Vec3d& p_W) const {
  const TsdfVoxel* v = layer_.voxelAt(p_W);
  return v && v->weight >= config_.state.min_weight ? v->distance : kUnknownF;
}

FootprintStats MapQueries::footprint(const Polygon2d& polygon_W, double z_min_m,
                                     double z_max_m) const {
  if (!isConvexPolygon(polygon_W.data(), polygon_W.size())) {
    throw std::invalid_argument("footprint: polygon must be convex with >= 3 finite vertices");
  }
  if (!(z_min_m <= z_max_m)) throw std::invalid_argument("footprint: z_min_m must be <= z_max_m");
  const double vs = layer_.voxelSize();
  Vec2d lo = polygon_W[0], hi = polygon_W[0];
  for (const Vec2d& p : polygon_W) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // A grid aligned with the voxel columns covering the polygon.
  const Vec2i i_lo = (lo / vs).array().floor().cast<int>();
  const Vec2i i_hi = (hi / vs).array().floor().cast<int>();
  GridGeometry grid;
  grid.origin_m = i_lo.cast<double>() * vs;
  grid.resolution_m = vs;
  grid.size_x = i_hi.x() - i_lo.x() + 1;
  grid.size_y = i_hi.y() - i_lo.y() + 1;
  // Voxel centres (k + 0.5)·vs within [z_min, z_max].
  const int kz0 = static_cast<int>(std::ceil(z_min_m / vs - 0.5));
  const int kz1 = static_cast<int>(std::floor(z_max_m / vs - 0.5));
  CachedReader reader(layer_);
  double sum = 0.0;
  std::size_t n = 0, columns = 0, empty_columns = 0;
  float t_min = std::numeric_limits<float>::infinity();
  forEachRowSpanInConvexPolygon(
      grid, polygon_W.data(), polygon_W.size(), [&](int iy, int ix0, int ix1) {
        for (int ix = ix0; ix < ix1; ++ix) {
          ++columns;
          bool any = false;
          for (int kz = kz0; kz <= kz1; ++kz) {
            const TsdfVoxel* v = reader.voxel(Vec3i(i_lo.x() + ix, i_lo.y() + iy, kz));
            if (state(v) != VoxelState::kOccupied || !(v->traversability_weight > 0.f)) continue;
            any = true;
            sum += v->traversability;
            t_min = std::min(t_min, v->traversability);
            ++n;
          }
          empty_columns += !any;
        }
      });
  FootprintStats s;
  s.cell_count = static_cast<std::uint32_t>(columns);
  s.unknown_fraction = columns ? static_cast<float>(empty_columns) / columns : 1.f;
  if (n > 0) {
    s.trav_avg = static_cast<float>(sum / n);
    s.trav_min = t_min;
  }
  return s;
}

std::vector<Vec3d> MapQueries::frustumDirections(const FrustumConfig& f) {
  f.validate();
  const double dang = f.subsample_m / f.max_range_m;
  const int nh = std::max(1, static_cast<int>(std::ceil(f.horizontal_fov_rad / dang)));
  const int nv = std::max(1, static_cast<int>(std::ceil(f.vertical_fov_rad / dang)));
  std::vector<Vec3d> dirs;
  dirs.reserve(static_cast<std::size_t>(nh) * nv);
  for (int j = 0; j < nv; ++j) {
    const double el = -0.5 * f.vertical_fov_rad + (j + 0.5) * f.vertical_fov_rad / nv;
    for (int i = 0; i < nh; ++i) {
      const double az = -0.5 * f.horizontal_fov_rad + (i + 0.5) * f.horizontal_fov_rad / nh;
      dirs.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    }
  }
  return dirs;
}

FrustumCounts MapQueries::frustum(const Transform& T_W_S, const FrustumConfig& f) const {
  return frustum(T_W_S, f, frustumDirections(f));
}

FrustumCounts MapQueries::frustum(const Transform& T_W_S, const FrustumConfig& f,
                                  const std::vector<Vec3d>& directions_S) const {
  const int steps = static_cast<int>(std::floor(f.max_range_m / f.subsample_m + 1e-9));
  const Vec3d o = T_W_S.translation();
  const double inv_vs = 1.0 / layer_.voxelSize();
  const Vec3d o_v = o * inv_vs;
  FrustumWalker walker(layer_, occupied_distance_m_, config_.state.min_weight);
  for (const Vec3d& d_S : directions_S) {
    const Vec3d step_W = (T_W_S.linear() * d_S) * (f.subsample_m * inv_vs);
    walker.walkRay(o_v, step_W, steps);
  }
  return walker.counts();
}

bool MapQueries::edgeInCollision(const Vec3d& a, const Vec3d& b, double radius_m) const {
  const Vec3d lo = a.cwiseMin(b).array() - radius_m;
  const Vec3d hi = a.cwiseMax(b).array() + radius_m;
  const Vec3i g_lo = layer_.voxelIndex(lo), g_hi = layer_.voxelIndex(hi);
  const Vec3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double r2 = radius_m * radius_m;
  CachedReader reader(layer_);
  for (int z = g_lo.z(); z <= g_hi.z(); ++z) {
    for (int y = g_lo.y(); y <= g_hi.y(); ++y) {
      for (int x = g_lo.x(); x <= g_hi.x(); ++x) {
        const Vec3i g(x, y, z);
        const Vec3d c = layer_.voxelCenter(g);
        const double t = len2 > 0 ? std::clamp((c - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        if ((a + t * ab - c).squaredNorm() > r2) continue;
        const VoxelState s = state(reader.voxel(g));
        if (s == VoxelState::kOccupied ||
            (s == VoxelState::kUnknown && config_.unknown_is_occupied)) {
          return true;
        }
      }
    }
  }
  return false;
}

}  // namespace me
