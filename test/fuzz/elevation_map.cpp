// libFuzzer harness of the elevation map file reader (elevation/elevation_map_io.h
// loadElevationMap, what the node's load_map reads). The map is configured with the size and
// resolution the input's header claims when they are a valid configuration of at most 256 x 256
// cells (else the default), and the trailing CRC-32 is recomputed, so the fuzzer reaches the
// checks behind them. A file must load or be refused with a reason; after a load the node
// recomputes the risk layers, which must stay finite or unknown (T^g in [0, 1] or NaN).
#include "fuzz_util.h"
#include "marsupial_explorer/elevation/elevation_map_io.h"
#include "marsupial_explorer/elevation/terrain_risk.h"

#include <cmath>
#include <vector>

namespace {

constexpr std::size_t kHeaderBytes = 40;  // magic, version, padding, resolution, 4 x i32

me::ElevationMap::Config configFor(const std::vector<std::uint8_t>& bytes) {
  me::ElevationMap::Config c;
  c.resolution_m = 0.1;
  c.length_x_m = c.length_y_m = 3.2;
  if (bytes.size() < kHeaderBytes) return c;
  double resolution = 0.0;
  std::int32_t size_x = 0, size_y = 0;
  std::memcpy(&resolution, bytes.data() + 16, 8);
  std::memcpy(&size_x, bytes.data() + 24, 4);
  std::memcpy(&size_y, bytes.data() + 28, 4);
  me::ElevationMap::Config claimed = c;
  claimed.resolution_m = resolution;
  claimed.length_x_m = size_x * resolution;
  claimed.length_y_m = size_y * resolution;
  if (!(size_x >= 3 && size_x <= 256 && size_y >= 3 && size_y <= 256)) return c;
  try {
    claimed.validate();
    const me::ElevationMap probe(claimed);
    if (probe.sizeX() == size_x && probe.sizeY() == size_y) return claimed;
  } catch (const std::exception&) {
  }
  return c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string& path = me_fuzz::scratchPath(".elev");
  static me_fuzz::ScratchRemover remover{path};
  std::vector<std::uint8_t> bytes(data, data + size);
  if (bytes.size() >= 4) {
    const std::uint32_t crc = me::crc32(bytes.data(), bytes.size() - 4);
    std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
  }
  me_fuzz::writeScratch(path, bytes.data(), bytes.size());
  me::ElevationMap map(configFor(bytes));
  const std::string error = me::loadElevationMap(path, &map);
  if (!error.empty()) {
    ME_FUZZ_CHECK(error.find(path) != std::string::npos);  // names the file
    return 0;
  }
  me::TerrainRisk risk{me::TerrainRisk::Config{}};
  risk.updateChanged(&map);
  me::TraversabilityGrid grid;
  map.toGrid(&grid);
  for (std::size_t i = 0; i < grid.traversability.size(); ++i) {
    const float t = grid.traversability[i];
    ME_FUZZ_CHECK(std::isnan(t) || (t >= 0.f && t <= 1.f));
    ME_FUZZ_CHECK(!std::isinf(grid.elevation[i]) && !std::isinf(grid.risk[i]));
  }
  return 0;
}
