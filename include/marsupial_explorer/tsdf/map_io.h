// Saving and loading a TSDF Layer (versioned header, FNV-1a checksum) and exporting its occupancy
// to an OctoMap .bt file. Loading checks the whole file before touching the layer. Thread-safe per
// call.
#pragma once

#include "marsupial_explorer/tsdf/layer.h"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace me {

class MapIoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// File layout, little-endian: "METSDF\r\n", u32 version, f64 voxel size, u32 voxels per side,
/// u64 block count, blocks sorted by index (3 × i32 index, N³ × 16-byte voxels), u64 FNV-1a of all
/// bytes before it.
constexpr std::uint32_t kTsdfFileVersion = 1;
/// Larger files are refused before reading: 4 GiB is ~500 k blocks of 8³ voxels, ~260 000 m³ at
/// 0.1 m, far beyond one mission's map.
constexpr std::size_t kMaxTsdfFileBytes = std::size_t{4} << 30;

std::vector<std::uint8_t> serializeLayer(const Layer& layer);
/// Throws MapIoError naming what is wrong (magic, version, size, checksum).
Layer deserializeLayer(const std::vector<std::uint8_t>& bytes, const std::string& what);

/// Writes atomically (common/atomic_file.h): on failure the old file stays as it was and no temp
/// file is left. Throws MapIoError naming the path and the reason.
void saveLayer(const Layer& layer, const std::string& path);
/// Replaces *layer only when the whole file is valid; throws MapIoError otherwise. Reads only a
/// regular file of at most kMaxTsdfFileBytes (not a directory or a device such as /dev/zero).
void loadLayer(const std::string& path, Layer* layer);

/// Writes occupied and free voxels into an octomap::OcTree at the voxel size and saves it as .bt.
/// Returns the number of occupied voxels written. Written atomically as saveLayer. Throws
/// MapIoError.
std::size_t exportOctomap(const Layer& layer, const StateConfig& state, const std::string& path);

std::uint64_t fnv1a64(const std::uint8_t* data, std::size_t size);

/// Packed voxels of one block (N³ × 16 bytes, little-endian floats), the VoxelBlock.msg data.
std::vector<std::uint8_t> packBlock(const Block& block);
/// Throws MapIoError when the size does not match.
void unpackBlock(const std::vector<std::uint8_t>& data, Block* block);

}  // namespace me
