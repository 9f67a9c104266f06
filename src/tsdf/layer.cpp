#include "marsupial_explorer/tsdf/layer.h"

#include "marsupial_explorer/common/config_check.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace me {

namespace {
constexpr std::size_t kMinSlots = 8;
}  // namespace

bool TsdfVoxel::operator==(const TsdfVoxel& o) const {
  return std::memcmp(this, &o, sizeof(TsdfVoxel)) == 0;
}

const char* toString(VoxelState s) {
  switch (s) {
    case VoxelState::kFree:
      return "free";
    case VoxelState::kOccupied:
      return "occupied";
    default:
      return "unknown";
  }
}

void StateConfig::validate() const {
  check(min_weight, GT, 0.f, "min_weight");
  check(occupied_distance_voxels, GT, 0.f, "occupied_distance_voxels");
}

Block::Block(const Vec3i& index, int voxels_per_side)
    : index_(index),
      n_(voxels_per_side),
      voxels_(static_cast<std::size_t>(voxels_per_side) * voxels_per_side * voxels_per_side) {}

Block& Block::operator=(const Block& o) {
  if (this == &o) return *this;
  if (o.voxels_.size() != voxels_.size()) {
    throw std::invalid_argument("Block: cannot assign a block of " +
                                std::to_string(o.voxels_.size()) + " voxels to one of " +
                                std::to_string(voxels_.size()));
  }
  index_ = o.index_;
  std::copy(o.voxels_.begin(), o.voxels_.end(), voxels_.begin());  // storage stays in place
  changed_ = o.changed_;
  return *this;
}

bool Block::operator==(const Block& o) const {
  return index_ == o.index_ && n_ == o.n_ &&
         std::memcmp(voxels_.data(), o.voxels_.data(), voxels_.size() * sizeof(TsdfVoxel)) == 0;
}

void Layer::Config::validate() const {
  check(voxel_size_m, GT, 0.0, "voxel_size_m");
  checkPowerOfTwo(voxels_per_side, "voxels_per_side");
  if (voxels_per_side != 8 && voxels_per_side != 16) {
    throw ConfigError("voxels_per_side",
                      "= " + std::to_string(voxels_per_side) + " must be 8 or 16");
  }
}

Layer::Layer(const Config& config) : config_(config) {
  config_.validate();
  inv_voxel_ = 1.0 / config_.voxel_size_m;
  block_size_m_ = config_.voxel_size_m * config_.voxels_per_side;
  shift_ = config_.voxels_per_side == 8 ? 3 : 4;
  voxels_per_block_ = static_cast<std::size_t>(config_.voxels_per_side) * config_.voxels_per_side *
                      config_.voxels_per_side;
  rebuildIndex(kMinSlots);
}

Layer::Layer(const Layer& o)
    : config_(o.config_),
      inv_voxel_(o.inv_voxel_),
      block_size_m_(o.block_size_m_),
      shift_(o.shift_),
      voxels_per_block_(o.voxels_per_block_) {
  blocks_.reserve(o.blocks_.size());
  for (const auto& kv : o.blocks_) blocks_.emplace(kv.first, std::make_unique<Block>(*kv.second));
  rebuildIndex(o.slots_.size());
}

Layer::Layer(Layer&& o)
    : config_(o.config_),
      inv_voxel_(o.inv_voxel_),
      block_size_m_(o.block_size_m_),
      shift_(o.shift_),
      voxels_per_block_(o.voxels_per_block_),
      blocks_(std::move(o.blocks_)),
      slots_(std::move(o.slots_)),
      slot_mask_(o.slot_mask_) {
  o.clear();
}

Layer& Layer::operator=(Layer&& o) {
  if (this != &o) {
    config_ = o.config_;
    inv_voxel_ = o.inv_voxel_;
    block_size_m_ = o.block_size_m_;
    shift_ = o.shift_;
    voxels_per_block_ = o.voxels_per_block_;
    blocks_ = std::move(o.blocks_);
    slots_ = std::move(o.slots_);
    slot_mask_ = o.slot_mask_;
    o.clear();
  }
  return *this;
}

Layer& Layer::operator=(const Layer& o) {
  if (this != &o) {
    Layer copy(o);
    *this = std::move(copy);
  }
  return *this;
}

std::int64_t Layer::maxBlockIndex(int voxels_per_side) {
  return std::numeric_limits<std::int32_t>::max() / voxels_per_side - 1;
}

bool Layer::blockIndexInRange(const Vec3i& index) const {
  const std::int64_t max = maxBlockIndex(config_.voxels_per_side);
  return std::abs(static_cast<std::int64_t>(index.x())) <= max &&
         std::abs(static_cast<std::int64_t>(index.y())) <= max &&
         std::abs(static_cast<std::int64_t>(index.z())) <= max;
}

Vec3i Layer::globalIndex(const Vec3i& block, std::size_t linear) const {
  const int n = config_.voxels_per_side;
  const int l = static_cast<int>(linear);
  return Vec3i(block.x() * n + (l & (n - 1)), block.y() * n + ((l >> shift_) & (n - 1)),
               block.z() * n + (l >> (2 * shift_)));
}

Block& Layer::allocateBlock(const Vec3i& index) {
  if (const Slot* s = find(index)) return *s->block;
  auto& owned = blocks_[index];
  owned = std::make_unique<Block>(index, config_.voxels_per_side);
  indexInsert(owned.get());
  return *owned;
}

bool Layer::removeBlock(const Vec3i& index) {
  if (blocks_.erase(index) == 0) return false;
  indexErase(index);
  return true;
}

void Layer::clear() {
  blocks_.clear();
  rebuildIndex(kMinSlots);
}

void Layer::indexInsert(Block* block) {
  // Grow at a load of 0.7 (linear probing stays short below it).
  if (10 * (blocks_.size() + 1) > 7 * slots_.size()) {
    rebuildIndex(2 * slots_.size());  // blocks_ already holds the new block
    return;
  }
  std::size_t k = hashOf(block->index()) & slot_mask_;
  while (slots_[k].used) k = (k + 1) & slot_mask_;
  slots_[k] = Slot{block->index(), true, block, block->data()};
}

void Layer::indexErase(const Vec3i& index) {
  std::size_t k = hashOf(index) & slot_mask_;
  while (!(slots_[k].used && slots_[k].index == index)) {
    if (!slots_[k].used) return;
    k = (k + 1) & slot_mask_;
  }
  // Backward-shift deletion: move later entries of the probe run into the hole when their home
  // slot lies at or before it (cyclically), so no tombstones are needed.
  std::size_t hole = k;
  for (std::size_t j = (hole + 1) & slot_mask_; slots_[j].used; j = (j + 1) & slot_mask_) {
    const std::size_t home = hashOf(slots_[j].index) & slot_mask_;
    if (((j - home) & slot_mask_) >= ((j - hole) & slot_mask_)) {
      slots_[hole] = slots_[j];
      hole = j;
    }
  }
  slots_[hole] = Slot{};
}

void Layer::rebuildIndex(std::size_t capacity) {
  capacity = std::max(capacity, kMinSlots);
  while (10 * blocks_.size() > 7 * capacity) capacity *= 2;
  slots_.assign(capacity, Slot{});
  slot_mask_ = capacity - 1;
  for (const auto& kv : blocks_) {
    std::size_t k = hashOf(kv.first) & slot_mask_;
    while (slots_[k].used) k = (k + 1) & slot_mask_;
    slots_[k] = Slot{kv.first, true, kv.second.get(), kv.second->data()};
  }
}

std::size_t Layer::memoryBytes() const {
  // voxels + Block object + hash node (key, pointer, next, cached hash) + bucket pointer, plus
  // the flat index.
  const std::size_t per_block = voxels_per_block_ * sizeof(TsdfVoxel) + sizeof(Block) +
                                sizeof(Vec3i) + 3 * sizeof(void*) + sizeof(std::size_t);
  return blocks_.size() * per_block + blocks_.bucket_count() * sizeof(void*) +
         slots_.size() * sizeof(Slot);
}

std::vector<Vec3i> Layer::sortedBlockIndices() const {
  std::vector<Vec3i> out;
  out.reserve(blocks_.size());
  for (const auto& kv : blocks_) out.push_back(kv.first);
  std::sort(out.begin(), out.end(), [](const Vec3i& a, const Vec3i& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  return out;
}

void Layer::setAllChanged(bool changed) {
  for (auto& kv : blocks_) kv.second->setChanged(changed);
}

bool Layer::operator==(const Layer& o) const {
  if (config_.voxel_size_m != o.config_.voxel_size_m ||
      config_.voxels_per_side != o.config_.voxels_per_side || blocks_.size() != o.blocks_.size()) {
    return false;
  }
  for (const auto& kv : blocks_) {
    const Block* b = o.block(kv.first);
    if (b == nullptr || !(*b == *kv.second)) return false;
  }
  return true;
}

}  // namespace me
