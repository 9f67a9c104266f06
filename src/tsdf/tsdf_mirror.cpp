#include "marsupial_explorer/tsdf/tsdf_mirror.h"

#include "marsupial_explorer/tsdf/map_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace me {

namespace {

/// Float on the wire against the double of the config (1e-6 m: the float's rounding).
bool sameVoxelSize(float wire_m, double config_m) {
  return std::fabs(wire_m - static_cast<float>(config_m)) <= 1e-6f;  // false for NaN
}

/// The shortest decimal that reads back as `wire_m` (0.2f → 0.2, not 0.200000003).
double fromWireFloat(float wire_m) {
  char text[32];
  for (int digits = 6; digits <= 9; ++digits) {
    std::snprintf(text, sizeof(text), "%.*g", digits, static_cast<double>(wire_m));
    const double d = std::strtod(text, nullptr);
    if (static_cast<float>(d) == wire_m) return d;
  }
  return wire_m;
}

std::string geometryText(double voxel_size_m, long voxels_per_side) {
  return std::to_string(voxel_size_m) + " m voxels, " + std::to_string(voxels_per_side) +
         " per block side";
}

/// Makes out-of-domain voxel values unknown; counts them.
void sanitize(Block* block, TsdfMirror::Stats* stats) {
  for (std::size_t i = 0; i < block->voxelCount(); ++i) {
    TsdfVoxel& v = block->voxel(i);
    if (!std::isfinite(v.distance) || !std::isfinite(v.weight) || v.weight < 0.f) {
      v = TsdfVoxel{};
      ++stats->voxels_dropped;
      continue;
    }
    const bool t_ok =
        std::isnan(v.traversability) || (v.traversability >= 0.f && v.traversability <= 1.f);
    const bool tw_ok = std::isfinite(v.traversability_weight) && v.traversability_weight >= 0.f;
    if (!t_ok || !tw_ok) {
      v.traversability = kUnknownF;
      v.traversability_weight = 0.f;
      ++stats->traversability_dropped;
    }
  }
}

}  // namespace

VoxelBlockArray extractBlocks(Layer* layer, bool full_map, bool clear_changed) {
  VoxelBlockArray out;
  out.voxel_size_m = static_cast<float>(layer->voxelSize());
  out.voxels_per_side = static_cast<std::uint32_t>(layer->voxelsPerSide());
  out.full_map = full_map;
  for (const Vec3i& i : layer->sortedBlockIndices()) {
    Block* b = layer->block(i);
    if (full_map || b->changed()) out.blocks.push_back(VoxelBlockData{i, packBlock(*b)});
    if (clear_changed) b->setChanged(false);
  }
  return out;
}

TsdfMirror::TsdfMirror(const Config& config) : config_(config), layer_(config.layer) {
  config_.validate();
}

Layer::Config TsdfMirror::geometryOf(const VoxelBlockArray& update) {
  const Layer::Config& current = layer_.config();
  if (sameVoxelSize(update.voxel_size_m, current.voxel_size_m) &&
      static_cast<std::int64_t>(update.voxels_per_side) == current.voxels_per_side) {
    return current;  // keeps the exact double
  }
  const std::string asked = geometryText(update.voxel_size_m, update.voxels_per_side);
  const std::string have = geometryText(current.voxel_size_m, current.voxels_per_side);
  if (!update.full_map) {
    throw MapIoError("VoxelBlockArray: " + asked + " does not match the map (" + have + ")");
  }
  if (!config_.accept_geometry_change) {
    ++stats_.geometry_changes_refused;
    throw MapIoError("VoxelBlockArray: a full map of " + asked + " would change the mirror's " +
                     have + "; refused (accept_geometry_change is false)");
  }
  Layer::Config config = current;
  config.voxel_size_m = fromWireFloat(update.voxel_size_m);
  config.voxels_per_side =
      static_cast<int>(std::min<std::uint32_t>(update.voxels_per_side, 1u << 30));
  try {
    config.validate();
  } catch (const std::exception& e) {
    throw MapIoError(std::string("VoxelBlockArray: ") + e.what());
  }
  return config;
}

std::vector<Vec3i> TsdfMirror::apply(const VoxelBlockArray& update) {
  const Layer::Config config = geometryOf(update);
  // Decode everything first, so a malformed block leaves the mirror unchanged.
  Layer staged(config);
  Stats counted;
  std::vector<Vec3i> kept;
  kept.reserve(update.blocks.size());
  for (const VoxelBlockData& d : update.blocks) {
    if (!staged.blockIndexInRange(d.index)) {
      ++counted.blocks_dropped;
      continue;
    }
    Block* block = &staged.allocateBlock(d.index);
    unpackBlock(d.data, block);
    sanitize(block, &counted);
    kept.push_back(d.index);
  }
  if (update.full_map) {
    layer_ = std::move(staged);
  } else {
    for (const Vec3i& i : kept) layer_.allocateBlock(i) = *staged.block(i);
  }
  stats_.blocks_dropped += counted.blocks_dropped;
  stats_.voxels_dropped += counted.voxels_dropped;
  stats_.traversability_dropped += counted.traversability_dropped;
  ++updates_;
  return kept;
}

}  // namespace me
