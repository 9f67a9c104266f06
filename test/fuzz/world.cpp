// libFuzzer harness of the world file parser (sim/world.h World::fromYamlString, the format of
// config/worlds/*.yaml and docs/worlds.md, read by mission_sim_node, make_bag and world_gen).
// The input is the YAML text. A world must be built or refused with std::runtime_error naming the
// key; a built world must answer the simulator's queries at its start: a finite signed distance,
// a ray that hits within its bounds or not at all, and the floor it was checked to stand on.
#include "marsupial_explorer/sim/world.h"
#include "fuzz_util.h"

#include <cmath>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string yaml(reinterpret_cast<const char*>(data), size);
  try {
    const me::World w = me::World::fromYamlString(yaml, "fuzz.yaml");
    const me::Vec3d start = w.info().start_W + me::Vec3d(0.0, 0.0, 0.3);
    ME_FUZZ_CHECK(std::isfinite(w.signedDistance(start)));
    ME_FUZZ_CHECK(!w.groundLevels(start.x(), start.y()).empty());
    for (const me::Vec3d& d : {me::Vec3d(1, 0, 0), me::Vec3d(0, 0, -1), me::Vec3d(-1, 1, 0.5)}) {
      if (const auto hit = w.raycast(start, d, 100.0)) {
        ME_FUZZ_CHECK(hit->distance_m >= 0.0 && hit->distance_m <= 100.0 + 1e-6);
        ME_FUZZ_CHECK(hit->point_W.allFinite() && hit->normal_W.allFinite());
      }
    }
  } catch (const std::runtime_error& e) {
    ME_FUZZ_CHECK(std::string(e.what()).find("fuzz.yaml") != std::string::npos);
  }
  return 0;
}
