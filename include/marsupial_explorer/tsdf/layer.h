// TSDF storage (paper §III-B, DESIGN.md §5.3): voxels of 16 bytes in blocks of N³ (N = 8 or 16),
// and a Layer hashing block indices to blocks for O(1) lookup and insert. Not thread-safe: one
// writer, or readers only.
#pragma once

#include "marsupial_explorer/common/types.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

namespace me {

/// One TSDF voxel: fused signed distance and weight, plus fused semantic traversability T^s and
/// its weight (paper §III-B; only voxels near the surface carry T^s).
struct TsdfVoxel {
  float distance = 0.f;              //!< signed distance to the surface [m], > 0 in front
  float weight = 0.f;                //!< 0 = never observed
  float traversability = kUnknownF;  //!< T^s in [0, 1], NaN = none
  float traversability_weight = 0.f;
  bool operator==(const TsdfVoxel& o) const;  //!< bitwise-equal floats (NaN == NaN)
};
static_assert(sizeof(TsdfVoxel) == 16, "a voxel must stay 16 bytes");

enum class VoxelState : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };
const char* toString(VoxelState s);

/// Occupied / free / unknown from distance and weight (paper: v^occ, v^fre, v^unk).
struct StateConfig {
  float min_weight = 1e-4f;               //!< a voxel with less weight is unknown
  float occupied_distance_voxels = 0.5f;  //!< distance < this · voxel size → occupied [voxels]
  void validate() const;
};

inline VoxelState voxelState(const TsdfVoxel& v, float occupied_distance_m, float min_weight) {
  if (!(v.weight >= min_weight)) return VoxelState::kUnknown;
  return v.distance < occupied_distance_m ? VoxelState::kOccupied : VoxelState::kFree;
}

struct Vec3iHash {
  std::size_t operator()(const Vec3i& i) const noexcept {
    return static_cast<std::size_t>(static_cast<std::uint32_t>(i.x()) * 73856093u ^
                                    static_cast<std::uint32_t>(i.y()) * 19349663u ^
                                    static_cast<std::uint32_t>(i.z()) * 83492791u);
  }
};

/// N³ voxels, x fastest: linear index = x + N·(y + N·z). The voxel storage never moves after
/// construction (Layer's index keeps a pointer to it): assigning a block of another size throws.
class Block {
 public:
  Block(const Vec3i& index, int voxels_per_side);
  Block(const Block&) = default;
  Block& operator=(const Block& o);
  const Vec3i& index() const { return index_; }
  int voxelsPerSide() const { return n_; }
  std::size_t voxelCount() const { return voxels_.size(); }
  TsdfVoxel& voxel(std::size_t linear) { return voxels_[linear]; }
  const TsdfVoxel& voxel(std::size_t linear) const { return voxels_[linear]; }
  TsdfVoxel* data() { return voxels_.data(); }
  const TsdfVoxel* data() const { return voxels_.data(); }
  bool changed() const { return changed_; }
  void setChanged(bool c) { changed_ = c; }
  bool operator==(const Block& o) const;

 private:
  Vec3i index_;
  int n_;
  std::vector<TsdfVoxel> voxels_;
  bool changed_ = true;
};

/// A hash map from block index to Block. Voxel (global index g) covers [g·s, (g+1)·s) per axis.
/// The blocks are owned by an unordered_map (blocks(), for iteration); lookups go through a flat
/// open-addressing index beside it (linear probing, a mixing integer hash, load ≤ 0.7) whose slots
/// hold the block's voxel pointer, so a lookup is one hash and usually one cache line.
class Layer {
 public:
  struct Config {
    double voxel_size_m = 0.1;  //!< voxel edge [m], > 0
    int voxels_per_side = 8;    //!< N, 8 or 16 (a power of two)
    void validate() const;
  };
  using BlockMap = std::unordered_map<Vec3i, std::unique_ptr<Block>, Vec3iHash>;

  explicit Layer(const Config& config);
  Layer(const Layer& o);
  Layer& operator=(const Layer& o);
  Layer(Layer&& o);  //!< leaves o empty
  Layer& operator=(Layer&& o);

  const Config& config() const { return config_; }
  double voxelSize() const { return config_.voxel_size_m; }
  int voxelsPerSide() const { return config_.voxels_per_side; }
  double blockSize() const { return block_size_m_; }
  int blockShift() const { return shift_; }

  Vec3i voxelIndex(const Vec3d& p_W) const {
    return Vec3i(static_cast<int>(std::floor(p_W.x() * inv_voxel_)),
                 static_cast<int>(std::floor(p_W.y() * inv_voxel_)),
                 static_cast<int>(std::floor(p_W.z() * inv_voxel_)));
  }
  Vec3i blockOfVoxel(const Vec3i& g) const {
    return Vec3i(g.x() >> shift_, g.y() >> shift_, g.z() >> shift_);
  }
  std::size_t linearOfVoxel(const Vec3i& g) const {
    const int m = config_.voxels_per_side - 1;
    return static_cast<std::size_t>((g.x() & m) + ((g.y() & m) << shift_) +
                                    ((g.z() & m) << (2 * shift_)));
  }
  Vec3d voxelCenter(const Vec3i& g) const { return (g.cast<double>().array() + 0.5) * voxelSize(); }
  /// Global index of voxel `linear` of a block; the block index must be in range (below).
  Vec3i globalIndex(const Vec3i& block, std::size_t linear) const;
  /// Largest |block index| per axis whose voxels all have a 32-bit global index (N voxels per
  /// block side); blocks beyond it are refused wherever they come from (map files, mirrors).
  static std::int64_t maxBlockIndex(int voxels_per_side);
  bool blockIndexInRange(const Vec3i& index) const;

  Block* block(const Vec3i& index) {  //!< nullptr when not allocated
    const Slot* s = find(index);
    return s ? s->block : nullptr;
  }
  const Block* block(const Vec3i& index) const {
    const Slot* s = find(index);
    return s ? s->block : nullptr;
  }
  /// The block's voxels (linear index as in Block), nullptr when not allocated; one lookup, no
  /// load of the Block object.
  const TsdfVoxel* blockVoxels(const Vec3i& index) const {
    const Slot* s = find(index);
    return s ? s->voxels : nullptr;
  }
  Block& allocateBlock(const Vec3i& index);  //!< existing or new (all voxels unobserved)
  bool removeBlock(const Vec3i& index);
  void clear();

  const TsdfVoxel* voxel(const Vec3i& g) const {  //!< nullptr when its block is not allocated
    const Slot* s = find(blockOfVoxel(g));
    return s ? s->voxels + linearOfVoxel(g) : nullptr;
  }
  TsdfVoxel* voxel(const Vec3i& g) {
    const Slot* s = find(blockOfVoxel(g));
    return s ? s->voxels + linearOfVoxel(g) : nullptr;
  }
  const TsdfVoxel* voxelAt(const Vec3d& p_W) const { return voxel(voxelIndex(p_W)); }

  std::size_t blockCount() const { return blocks_.size(); }
  std::size_t voxelCount() const { return blocks_.size() * voxels_per_block_; }
  std::size_t voxelsPerBlock() const { return voxels_per_block_; }
  /// Heap bytes held by voxels plus per-block overhead (Block object, hash node, index slots).
  std::size_t memoryBytes() const;
  const BlockMap& blocks() const { return blocks_; }
  std::vector<Vec3i> sortedBlockIndices() const;  //!< lexicographic (x, y, z)
  void setAllChanged(bool changed);
  bool operator==(const Layer& o) const;  //!< same geometry, blocks and voxels (not flags)

 private:
  struct Slot {
    Vec3i index = Vec3i::Zero();
    bool used = false;
    Block* block = nullptr;
    TsdfVoxel* voxels = nullptr;
  };
  static std::size_t hashOf(const Vec3i& i) {
    std::uint64_t h =
        static_cast<std::uint64_t>(static_cast<std::uint32_t>(i.x())) * 0x9E3779B97F4A7C15ull +
        static_cast<std::uint64_t>(static_cast<std::uint32_t>(i.y())) * 0xC2B2AE3D27D4EB4Full +
        static_cast<std::uint64_t>(static_cast<std::uint32_t>(i.z())) * 0x165667B19E3779F9ull;
    h ^= h >> 29;
    h *= 0xBF58476D1CE4E5B9ull;
    return static_cast<std::size_t>(h ^ (h >> 32));
  }
  const Slot* find(const Vec3i& index) const {
    for (std::size_t k = hashOf(index) & slot_mask_;; k = (k + 1) & slot_mask_) {
      const Slot& s = slots_[k];
      if (!s.used) return nullptr;
      if (s.index == index) return &s;
    }
  }
  void indexInsert(Block* block);
  void indexErase(const Vec3i& index);
  void rebuildIndex(std::size_t capacity);

  Config config_;
  double inv_voxel_;
  double block_size_m_;
  int shift_;
  std::size_t voxels_per_block_;
  BlockMap blocks_;
  std::vector<Slot> slots_;  //!< power-of-two size, never full
  std::size_t slot_mask_ = 0;
};

}  // namespace me
