#include "marsupial_explorer/elevation/elevation_map_io.h"

#include "marsupial_explorer/common/atomic_file.h"
#include "marsupial_explorer/common/file_read.h"

#include <array>
#include <cmath>
#include <cstring>
#include <vector>

namespace me {

namespace {

constexpr char kMagic[8] = {'M', 'E', 'E', 'L', 'E', 'V', 'M', 'P'};

// Layout (little-endian, as written by this machine): magic[8], u32 version, f64 resolution,
// i32 size_x, i32 size_y, i32 gx0, i32 gy0, f32 height[size_x·size_y] (local row-major),
// f32 variance[...], u32 crc32 of all preceding bytes.
struct FileHeader {
  char magic[8];
  std::uint32_t version;
  double resolution_m;
  std::int32_t size_x, size_y, gx0, gy0;
};

std::array<std::uint32_t, 256> makeTable() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}

template <typename T>
void append(std::vector<char>* buf, const T* data, std::size_t count) {
  const char* p = reinterpret_cast<const char*>(data);
  buf->insert(buf->end(), p, p + sizeof(T) * count);
}

}  // namespace

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc) {
  static const std::array<std::uint32_t, 256> table = makeTable();
  const auto* p = static_cast<const unsigned char*>(data);
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ p[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

std::string saveElevationMap(const ElevationMap& map, const std::string& path) {
  TraversabilityGrid grid;
  map.toGrid(&grid);
  FileHeader h{};
  std::memcpy(h.magic, kMagic, sizeof(kMagic));
  h.version = kElevationMapFileVersion;
  h.resolution_m = map.resolution();
  h.size_x = map.sizeX();
  h.size_y = map.sizeY();
  h.gx0 = map.originCellX();
  h.gy0 = map.originCellY();
  std::vector<char> buf;
  append(&buf, &h, 1);
  append(&buf, grid.elevation.data(), grid.elevation.size());
  append(&buf, grid.variance.data(), grid.variance.size());
  const std::uint32_t crc = crc32(buf.data(), buf.size());
  append(&buf, &crc, 1);
  return writeFileAtomically(path, buf.data(), buf.size());
}

std::string loadElevationMap(const std::string& path, ElevationMap* map) {
  std::vector<std::uint8_t> buf;
  if (std::string why = readRegularFile(path, kMaxElevationFileBytes, &buf); !why.empty()) {
    return why;
  }
  const std::string name = "'" + path + "'";
  FileHeader h{};
  if (buf.size() < sizeof(h) + sizeof(std::uint32_t)) {
    return name + " is too short (" + std::to_string(buf.size()) + " bytes) for an elevation map";
  }
  std::memcpy(&h, buf.data(), sizeof(h));
  if (std::memcmp(h.magic, kMagic, sizeof(kMagic)) != 0) {
    return name + " is not an elevation map file";
  }
  if (h.version != kElevationMapFileVersion) {
    return name + ": unsupported file version " + std::to_string(h.version);
  }
  if (h.size_x <= 0 || h.size_y <= 0) return name + ": bad map size in the header";
  constexpr std::int32_t kMaxOriginCell = 1 << 30;  // gx0 + size_x must not overflow
  if (std::abs(h.gx0) > kMaxOriginCell || std::abs(h.gy0) > kMaxOriginCell) {
    return name + ": origin cell out of range in the header";
  }
  // Both sizes are below 2^31, so the product fits; compare it with what the file holds before
  // computing any byte count from it.
  const std::uint64_t cells = static_cast<std::uint64_t>(h.size_x) * h.size_y;
  const std::uint64_t body = buf.size() - sizeof(h) - sizeof(std::uint32_t);
  if (cells > body / (2 * sizeof(float)) || 2 * cells * sizeof(float) != body) {
    return name + ": the header says " + std::to_string(h.size_x) + " x " +
           std::to_string(h.size_y) + " cells (" + std::to_string(2 * sizeof(float)) +
           " bytes each), the file has " + std::to_string(body) + " bytes of cells (truncated?)";
  }
  std::uint32_t stored = 0;
  std::memcpy(&stored, buf.data() + buf.size() - sizeof(stored), sizeof(stored));
  if (crc32(buf.data(), buf.size() - sizeof(stored)) != stored) {
    return name + ": checksum mismatch (corrupt file)";
  }
  if (!(std::abs(h.resolution_m - map->resolution()) <= 1e-9) || h.size_x != map->sizeX() ||
      h.size_y != map->sizeY()) {
    return name + ": the file's map (" + std::to_string(h.size_x) + "x" + std::to_string(h.size_y) +
           " at " + std::to_string(h.resolution_m) + " m) does not match this map's configuration";
  }
  const float* height = reinterpret_cast<const float*>(buf.data() + sizeof(h));
  std::vector<float> values(2 * cells);
  std::memcpy(values.data(), height, 2 * cells * sizeof(float));
  // A known cell (height not NaN) has a finite height of a sane size and a positive, finite
  // variance, as the map writes them; anything else is a corrupt or foreign file.
  for (std::uint64_t k = 0; k < cells; ++k) {
    const float z = values[k], var = values[cells + k];
    if (std::isnan(z)) continue;
    if (!(std::abs(z) <= kMaxAbsElevationM) || !(var > 0.f) || !std::isfinite(var)) {
      return name + ": cell " + std::to_string(k) + " has height " + std::to_string(z) +
             " m and variance " + std::to_string(var) +
             " m^2 (a known cell needs |height| <= " + std::to_string(kMaxAbsElevationM) +
             " m and a positive, finite variance)";
    }
  }
  map->clear();
  map->moveToOriginCell(h.gx0, h.gy0);
  for (int iy = 0; iy < h.size_y; ++iy) {
    for (int ix = 0; ix < h.size_x; ++ix) {
      const std::size_t k = static_cast<std::size_t>(iy) * h.size_x + ix;
      if (std::isnan(values[k])) continue;
      map->setCell(h.gx0 + ix, h.gy0 + iy, values[k], values[cells + k]);
    }
  }
  return "";
}

}  // namespace me
