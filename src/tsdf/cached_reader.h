// Voxel lookups through a small direct-mapped cache of block pointers, shared by the TSDF's
// queries (map_queries.cpp) and its frustum walkers (map_queries_frustum.cpp). Private to
// src/tsdf/. Not thread-safe: one reader per query.
#pragma once

#include "marsupial_explorer/tsdf/layer.h"

#include <array>
#include <limits>

namespace me {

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

}  // namespace me
