// libFuzzer harness of the TSDF map file reader (tsdf/map_io.h deserializeLayer, what load_map
// and tsdf_integrate read). The trailing FNV-1a checksum of the input is recomputed first, so the
// fuzzer reaches the header and block checks behind it (a wrong checksum alone is refused, as
// test_tsdf_io checks). A file must load or throw MapIoError; a loaded layer must have a valid
// geometry, voxel indices that do not overflow, and survive a save / load round trip unchanged.
#include "fuzz_util.h"
#include "marsupial_explorer/tsdf/map_io.h"

#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> bytes(data, data + size);
  if (bytes.size() >= 8) {
    const std::uint64_t sum = me::fnv1a64(bytes.data(), bytes.size() - 8);
    std::memcpy(bytes.data() + bytes.size() - 8, &sum, 8);
  }
  me::Layer layer(me::Layer::Config{});
  try {
    layer = me::deserializeLayer(bytes, "fuzz");
  } catch (const me::MapIoError&) {
    return 0;
  }
  layer.config().validate();
  for (const auto& kv : layer.blocks()) {
    // The first and last voxel of each block: their global indices and centres, as the node's
    // occupied_voxels and mesh compute them.
    const std::size_t last = kv.second->voxelCount() - 1;
    for (std::size_t linear : {std::size_t{0}, last}) {
      const me::Vec3i g = layer.globalIndex(kv.first, linear);
      ME_FUZZ_CHECK(layer.blockOfVoxel(g) == kv.first);
      ME_FUZZ_CHECK(layer.linearOfVoxel(g) == linear);
      ME_FUZZ_CHECK(layer.voxel(g) == &kv.second->voxel(linear));
      const me::Vec3d c = layer.voxelCenter(g);
      ME_FUZZ_CHECK(layer.voxelIndex(c) == g);
    }
  }
  const me::Layer again = me::deserializeLayer(me::serializeLayer(layer), "round trip");
  ME_FUZZ_CHECK(again == layer);
  return 0;
}
