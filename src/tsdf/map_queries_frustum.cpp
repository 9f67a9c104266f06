// MapQueries' frustum counts (the gain's Φ, eq. 5): rays sampled every subsample_m out to the
// range, each voxel counted once per query. Two walkers: one over a flat grid of the blocks the
// frustum's box covers (with an AVX2 clone of its index loop chosen at run time), one through the
// block cache where that box is too large.
#include "marsupial_explorer/tsdf/map_queries.h"

#include "cached_reader.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
// The frustum walker has an AVX2 clone of its index loop, chosen at run time (the package is
// built for baseline x86-64).
#include <immintrin.h>
#define ME_FRUSTUM_AVX2 1
#define ME_TARGET_AVX2 __attribute__((target("avx2")))
#endif

namespace me {

namespace {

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

/// The frustum walker used when the box of blocks the samples can fall into is small: a dense grid
/// of block voxel pointers over that box, resolved from the layer on first use. A sample's block
/// is then one load at an index computed with its voxel index (no hash, no comparison of block
/// keys, no branch on block changes). Same samples and states as FrustumWalker.
class GridFrustumWalker {
 public:
  /// lo, hi: the box of block indices (inclusive) that contains every sample.
  GridFrustumWalker(const Layer& layer, float occupied_distance_m, float min_weight,
                    const Vec3i& lo, const Vec3i& hi)
      : layer_(layer),
        shift_(layer.blockShift()),
        mask_(layer.voxelsPerSide() - 1),
        occupied_distance_m_(occupied_distance_m),
        min_weight_(min_weight),
        lo_(lo),
        nx_(hi.x() - lo.x() + 1),
        nxy_(nx_ * (hi.y() - lo.y() + 1)) {
    grid_.assign(static_cast<std::size_t>(nxy_) * (hi.z() - lo.z() + 1), unresolved());
  }
  void walkRay(const Vec3d& o, const Vec3d& s, int steps) {
    for (int k0 = 1; k0 <= steps; k0 += kChunk) {
      const int m = std::min(kChunk, steps - k0 + 1);
      indices(o, s, k0, m);
      if (classify(m)) return;
    }
  }
#if defined(ME_FRUSTUM_AVX2)
  ME_TARGET_AVX2 void walkRayAvx2(const Vec3d& o, const Vec3d& s, int steps) {
    for (int k0 = 1; k0 <= steps; k0 += kChunk) {
      const int m = std::min(kChunk, steps - k0 + 1);
      indicesAvx2(o, s, k0, m);
      if (classify(m)) return;
    }
  }
#endif
  FrustumCounts counts() const {
    FrustumCounts c;
    c.unknown = n_[0];
    c.free = n_[1];
    c.occupied = n_[2];
    return c;
  }

 private:
  static constexpr int kChunk = 16;  // a multiple of 4
  /// The grid's mark of a block not looked up yet (nullptr: looked up, not allocated).
  static const TsdfVoxel* unresolved() {
    static const TsdfVoxel mark;
    return &mark;
  }
  const TsdfVoxel* resolve(int b) {
    const int z = b / nxy_, rest = b - z * nxy_, y = rest / nx_, x = rest - y * nx_;
    return grid_[b] = layer_.blockVoxels(Vec3i(lo_.x() + x, lo_.y() + y, lo_.z() + z));
  }
  /// Counts the first m samples of the chunk; true when the ray stops (an occupied sample).
  bool classify(int m) {
    std::size_t unknown = 0;
    int i = 0;
    bool stop = false;
    for (; i < m; ++i) {
      const TsdfVoxel* b = grid_[block_[i]];
      if (__builtin_expect(b == unresolved(), 0)) b = resolve(block_[i]);
      if (b == nullptr) {
        ++unknown;
        continue;
      }
      const TsdfVoxel* v = b + lin_[i];
      if (!(v->weight >= min_weight_)) {
        ++unknown;
        continue;
      }
      if (v->distance < occupied_distance_m_) {
        stop = true;
        break;
      }
    }
    n_[0] += unknown;
    n_[1] += i - unknown;
    n_[2] += stop;
    return stop;
  }
  void indices(const Vec3d& o, const Vec3d& s, int k0, int m);
#if defined(ME_FRUSTUM_AVX2)
  ME_TARGET_AVX2 void indicesAvx2(const Vec3d& o, const Vec3d& s, int k0, int m);
#endif

  const Layer& layer_;
  const int shift_, mask_;
  const float occupied_distance_m_, min_weight_;
  const Vec3i lo_;
  const int nx_, nxy_;
  std::vector<const TsdfVoxel*> grid_;  //!< x fastest over the block box
  std::size_t n_[3] = {0, 0, 0};
  alignas(16) int block_[kChunk], lin_[kChunk];  //!< grid index and in-block index per sample
};

#if defined(__SSE2__)
/// The low 32 bits of a · b per lane (SSE2 has no pmulld).
inline __m128i mullo32(__m128i a, __m128i b) {
  const __m128i even = _mm_mul_epu32(a, b);
  const __m128i odd = _mm_mul_epu32(_mm_srli_si128(a, 4), _mm_srli_si128(b, 4));
  return _mm_unpacklo_epi32(_mm_shuffle_epi32(even, _MM_SHUFFLE(0, 0, 2, 0)),
                            _mm_shuffle_epi32(odd, _MM_SHUFFLE(0, 0, 2, 0)));
}
void GridFrustumWalker::indices(const Vec3d& o, const Vec3d& s, int k0, int m) {
  const __m128i sh = _mm_cvtsi32_si128(shift_), sh2 = _mm_cvtsi32_si128(2 * shift_);
  const __m128i mask = _mm_set1_epi32(mask_);
  const __m128i lox = _mm_set1_epi32(lo_.x()), loy = _mm_set1_epi32(lo_.y()),
                loz = _mm_set1_epi32(lo_.z());
  const __m128i nx = _mm_set1_epi32(nx_), nxy = _mm_set1_epi32(nxy_);
  for (int i = 0; i < m; i += 4) {
    const int k = k0 + i;
    const __m128d k01 = _mm_set_pd(k + 1, k), k23 = _mm_set_pd(k + 3, k + 2);
    const __m128i x = floor4(o.x(), s.x(), k01, k23), y = floor4(o.y(), s.y(), k01, k23),
                  z = floor4(o.z(), s.z(), k01, k23);
    const __m128i bx = _mm_sub_epi32(_mm_sra_epi32(x, sh), lox);
    const __m128i by = _mm_sub_epi32(_mm_sra_epi32(y, sh), loy);
    const __m128i bz = _mm_sub_epi32(_mm_sra_epi32(z, sh), loz);
    _mm_store_si128(reinterpret_cast<__m128i*>(block_ + i),
                    _mm_add_epi32(bx, _mm_add_epi32(mullo32(by, nx), mullo32(bz, nxy))));
    const __m128i yz = _mm_add_epi32(_mm_sll_epi32(_mm_and_si128(y, mask), sh),
                                     _mm_sll_epi32(_mm_and_si128(z, mask), sh2));
    _mm_store_si128(reinterpret_cast<__m128i*>(lin_ + i),
                    _mm_add_epi32(_mm_and_si128(x, mask), yz));
  }
}
#else
void GridFrustumWalker::indices(const Vec3d& o, const Vec3d& s, int k0, int m) {
  for (int i = 0; i < m; ++i) {
    const double k = k0 + i;
    const int x = floorToInt(o.x() + k * s.x()), y = floorToInt(o.y() + k * s.y()),
              z = floorToInt(o.z() + k * s.z());
    block_[i] = ((x >> shift_) - lo_.x()) + nx_ * ((y >> shift_) - lo_.y()) +
                nxy_ * ((z >> shift_) - lo_.z());
    lin_[i] = (x & mask_) + ((y & mask_) << shift_) + ((z & mask_) << (2 * shift_));
  }
}
#endif

#if defined(ME_FRUSTUM_AVX2)
/// Four samples per step: floor(o + k·s) by vroundpd, the same IEEE operations as the SSE2 and
/// scalar forms (multiply, then add; no FMA), so every path takes the same voxels.
ME_TARGET_AVX2 void GridFrustumWalker::indicesAvx2(const Vec3d& o, const Vec3d& s, int k0, int m) {
  const __m128i sh = _mm_cvtsi32_si128(shift_), sh2 = _mm_cvtsi32_si128(2 * shift_);
  const __m128i mask = _mm_set1_epi32(mask_);
  const __m128i lox = _mm_set1_epi32(lo_.x()), loy = _mm_set1_epi32(lo_.y()),
                loz = _mm_set1_epi32(lo_.z());
  const __m128i nx = _mm_set1_epi32(nx_), nxy = _mm_set1_epi32(nxy_);
  const __m256d ox = _mm256_set1_pd(o.x()), oy = _mm256_set1_pd(o.y()), oz = _mm256_set1_pd(o.z());
  const __m256d sx = _mm256_set1_pd(s.x()), sy = _mm256_set1_pd(s.y()), sz = _mm256_set1_pd(s.z());
  const __m256d four = _mm256_set1_pd(4.0);
  __m256d k = _mm256_add_pd(_mm256_set1_pd(k0), _mm256_set_pd(3, 2, 1, 0));
  for (int i = 0; i < m; i += 4, k = _mm256_add_pd(k, four)) {
    const __m128i x = _mm256_cvtpd_epi32(_mm256_floor_pd(_mm256_add_pd(ox, _mm256_mul_pd(k, sx))));
    const __m128i y = _mm256_cvtpd_epi32(_mm256_floor_pd(_mm256_add_pd(oy, _mm256_mul_pd(k, sy))));
    const __m128i z = _mm256_cvtpd_epi32(_mm256_floor_pd(_mm256_add_pd(oz, _mm256_mul_pd(k, sz))));
    const __m128i bx = _mm_sub_epi32(_mm_sra_epi32(x, sh), lox);
    const __m128i by = _mm_sub_epi32(_mm_sra_epi32(y, sh), loy);
    const __m128i bz = _mm_sub_epi32(_mm_sra_epi32(z, sh), loz);
    _mm_store_si128(
        reinterpret_cast<__m128i*>(block_ + i),
        _mm_add_epi32(bx, _mm_add_epi32(_mm_mullo_epi32(by, nx), _mm_mullo_epi32(bz, nxy))));
    const __m128i yz = _mm_add_epi32(_mm_sll_epi32(_mm_and_si128(y, mask), sh),
                                     _mm_sll_epi32(_mm_and_si128(z, mask), sh2));
    _mm_store_si128(reinterpret_cast<__m128i*>(lin_ + i),
                    _mm_add_epi32(_mm_and_si128(x, mask), yz));
  }
}

bool cpuHasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
#endif

/// Largest grid of block pointers the frustum query sets up, and at most this many grid entries per
/// sample (beyond, filling the grid would cost more than hashing: FrustumWalker is used).
constexpr std::size_t kMaxGridEntries = std::size_t{1} << 20;
constexpr std::size_t kMaxGridEntriesPerSample = 2;
}  // namespace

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
  const double step_scale = f.subsample_m * inv_vs;
  if (steps < 1 || directions_S.empty()) return FrustumCounts{};
  // The box of blocks of all samples: per axis, floor(o + k·s) is monotone in k (IEEE rounding
  // is monotone), so a ray's samples lie between its first and last; one block of margin for a
  // build that would fuse o + k·s differently in the walker than here.
  Vec3i lo = Vec3i::Constant(std::numeric_limits<int>::max());
  Vec3i hi = Vec3i::Constant(std::numeric_limits<int>::min());
  bool in_range = true;
  const int shift = layer_.blockShift();
  for (const Vec3d& d_S : directions_S) {
    const Vec3d step_W = (T_W_S.linear() * d_S) * step_scale;
    for (int a = 0; a < 3; ++a) {
      const double first = o_v[a] + 1.0 * step_W[a];
      const double last = o_v[a] + static_cast<double>(steps) * step_W[a];
      in_range = in_range && std::fabs(first) < 1e9 && std::fabs(last) < 1e9;
      const int b0 = floorToInt(first) >> shift, b1 = floorToInt(last) >> shift;
      lo[a] = std::min(lo[a], std::min(b0, b1) - 1);
      hi[a] = std::max(hi[a], std::max(b0, b1) + 1);
    }
  }
  const std::size_t samples = directions_S.size() * static_cast<std::size_t>(steps);
  std::size_t entries = kMaxGridEntries + 1;
  if (in_range) {
    const Vec3i n = hi - lo + Vec3i::Ones();
    if (n.maxCoeff() <= static_cast<int>(kMaxGridEntries)) {
      entries = static_cast<std::size_t>(n.x()) * static_cast<std::size_t>(n.y()) *
                static_cast<std::size_t>(n.z());
    }
  }
  if (entries > kMaxGridEntries || entries > kMaxGridEntriesPerSample * samples) {
    FrustumWalker walker(layer_, occupied_distance_m_, config_.state.min_weight);
    for (const Vec3d& d_S : directions_S) {
      walker.walkRay(o_v, (T_W_S.linear() * d_S) * step_scale, steps);
    }
    return walker.counts();
  }
  GridFrustumWalker walker(layer_, occupied_distance_m_, config_.state.min_weight, lo, hi);
#if defined(ME_FRUSTUM_AVX2)
  if (cpuHasAvx2()) {
    for (const Vec3d& d_S : directions_S) {
      walker.walkRayAvx2(o_v, (T_W_S.linear() * d_S) * step_scale, steps);
    }
    return walker.counts();
  }
#endif
  for (const Vec3d& d_S : directions_S) {
    walker.walkRay(o_v, (T_W_S.linear() * d_S) * step_scale, steps);
  }
  return walker.counts();
}

}  // namespace me
