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

/// CRC-32 (IEEE 802.3, reflected, as zlib's crc32).
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

/// Writes the map to `path`. Returns an empty string on success, else why not.
std::string saveElevationMap(const ElevationMap& map, const std::string& path);

/// Replaces the map's position, heights and variances by the file's (derived layers cleared,
/// the whole map marked changed). Returns an empty string on success, else why not.
std::string loadElevationMap(const std::string& path, ElevationMap* map);

}  // namespace me
