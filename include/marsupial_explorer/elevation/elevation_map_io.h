// Saving and loading an ElevationMap's height and variance layers: a versioned binary file with
// a CRC-32 over everything before it. Loading refuses a corrupt, truncated, foreign or
// mismatched (resolution, size) file and leaves the map unchanged. Free functions; the map must
// not be used concurrently.
#pragma once

#include "marsupial_explorer/elevation/elevation_map.h"

#include <cstdint>
#include <string>

namespace me {

constexpr std::uint32_t kElevationMapFileVersion = 1;
/// Larger files are refused before reading (a 10 000 × 10 000 map is 800 MB).
constexpr std::size_t kMaxElevationFileBytes = std::size_t{1} << 30;
/// A known cell of a loaded file must lie within this of the map frame's origin [m] (and have a
/// positive, finite variance); else the file is refused.
constexpr float kMaxAbsElevationM = 1e5f;

/// CRC-32 (IEEE 802.3, reflected, as zlib's crc32).
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

/// Writes the map to `path` atomically (common/atomic_file.h: on failure the old file stays as it
/// was and no temp file is left). Returns an empty string on success, else why not.
std::string saveElevationMap(const ElevationMap& map, const std::string& path);

/// Replaces the map's position, heights and variances by the file's (derived layers cleared,
/// the whole map marked changed). Reads only a regular file of at most kMaxElevationFileBytes;
/// refuses a known cell with a non-finite or absurd height or a variance that is not positive.
/// Returns an empty string on success, else why not (the map then unchanged).
std::string loadElevationMap(const std::string& path, ElevationMap* map);

}  // namespace me
