#include "marsupial_explorer/tsdf/map_io.h"

#include "marsupial_explorer/common/atomic_file.h"
#include "marsupial_explorer/common/file_read.h"

#include <octomap/OcTree.h>

#include <cstring>

namespace me {

namespace {
constexpr char kMagic[8] = {'M', 'E', 'T', 'S', 'D', 'F', '\r', '\n'};
constexpr std::size_t kHeaderBytes = 8 + 4 + 8 + 4 + 8;

template <typename T>
void put(std::vector<std::uint8_t>* out, const T& v) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
  out->insert(out->end(), p, p + sizeof(T));
}
template <typename T>
T get(const std::vector<std::uint8_t>& in, std::size_t* pos) {
  T v;
  std::memcpy(&v, in.data() + *pos, sizeof(T));
  *pos += sizeof(T);
  return v;
}
}  // namespace

std::uint64_t fnv1a64(const std::uint8_t* data, std::size_t size) {
  std::uint64_t h = 14695981039346656037ull;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= data[i];
    h *= 1099511628211ull;
  }
  return h;
}

std::vector<std::uint8_t> packBlock(const Block& block) {
  std::vector<std::uint8_t> out(block.voxelCount() * sizeof(TsdfVoxel));
  std::memcpy(out.data(), block.data(), out.size());
  return out;
}

void unpackBlock(const std::vector<std::uint8_t>& data, Block* block) {
  if (data.size() != block->voxelCount() * sizeof(TsdfVoxel)) {
    throw MapIoError("block data has " + std::to_string(data.size()) + " bytes, expected " +
                     std::to_string(block->voxelCount() * sizeof(TsdfVoxel)));
  }
  std::memcpy(block->data(), data.data(), data.size());
}

std::vector<std::uint8_t> serializeLayer(const Layer& layer) {
  std::vector<std::uint8_t> out;
  const std::size_t block_bytes = 12 + layer.voxelsPerBlock() * sizeof(TsdfVoxel);
  out.reserve(kHeaderBytes + layer.blockCount() * block_bytes + 8);
  out.resize(sizeof(kMagic));
  std::memcpy(out.data(), kMagic, sizeof(kMagic));
  put(&out, kTsdfFileVersion);
  put(&out, layer.voxelSize());
  put(&out, static_cast<std::uint32_t>(layer.voxelsPerSide()));
  put(&out, static_cast<std::uint64_t>(layer.blockCount()));
  for (const Vec3i& i : layer.sortedBlockIndices()) {
    put(&out, i.x());
    put(&out, i.y());
    put(&out, i.z());
    const Block* b = layer.block(i);
    const auto* p = reinterpret_cast<const std::uint8_t*>(b->data());
    out.insert(out.end(), p, p + b->voxelCount() * sizeof(TsdfVoxel));
  }
  put(&out, fnv1a64(out.data(), out.size()));
  return out;
}

Layer deserializeLayer(const std::vector<std::uint8_t>& in, const std::string& what) {
  const std::string pre = what + ": ";
  if (in.size() < kHeaderBytes + 8) {
    throw MapIoError(pre + "truncated (" + std::to_string(in.size()) + " bytes, header needs " +
                     std::to_string(kHeaderBytes + 8) + ")");
  }
  if (std::memcmp(in.data(), kMagic, 8) != 0) throw MapIoError(pre + "not a TSDF map (bad magic)");
  std::size_t pos = 8;
  const auto version = get<std::uint32_t>(in, &pos);
  if (version != kTsdfFileVersion) {
    throw MapIoError(pre + "unsupported version " + std::to_string(version) + " (expected " +
                     std::to_string(kTsdfFileVersion) + ")");
  }
  Layer::Config config;
  config.voxel_size_m = get<double>(in, &pos);
  config.voxels_per_side = static_cast<int>(get<std::uint32_t>(in, &pos));
  const auto blocks = get<std::uint64_t>(in, &pos);
  try {
    config.validate();
  } catch (const std::exception& e) {
    throw MapIoError(pre + "corrupt header: " + e.what());
  }
  const std::size_t n3 = static_cast<std::size_t>(config.voxels_per_side) * config.voxels_per_side *
                         config.voxels_per_side;
  const std::size_t block_bytes = 12 + n3 * sizeof(TsdfVoxel);
  const std::size_t body = in.size() - kHeaderBytes - 8;
  if (blocks > body / block_bytes || blocks * block_bytes != body) {
    throw MapIoError(pre + "truncated or corrupt: header says " + std::to_string(blocks) +
                     " blocks (" + std::to_string(blocks * block_bytes) + " bytes), file has " +
                     std::to_string(body) + " bytes of blocks");
  }
  std::uint64_t stored;
  std::memcpy(&stored, in.data() + in.size() - 8, 8);
  if (stored != fnv1a64(in.data(), in.size() - 8)) {
    throw MapIoError(pre + "checksum mismatch (corrupt file)");
  }
  Layer layer(config);
  for (std::uint64_t b = 0; b < blocks; ++b) {
    Vec3i i;
    i.x() = get<std::int32_t>(in, &pos);
    i.y() = get<std::int32_t>(in, &pos);
    i.z() = get<std::int32_t>(in, &pos);
    // saveLayer writes each block once, at an index whose voxels have a 32-bit index.
    const auto where = [&] {
      return "block " + std::to_string(b) + " (" + std::to_string(i.x()) + ", " +
             std::to_string(i.y()) + ", " + std::to_string(i.z()) + ")";
    };
    if (!layer.blockIndexInRange(i)) {
      throw MapIoError(pre + "corrupt: " + where() + " is beyond the largest block index " +
                       std::to_string(Layer::maxBlockIndex(config.voxels_per_side)));
    }
    if (layer.block(i)) throw MapIoError(pre + "corrupt: " + where() + " appears twice");
    Block& block = layer.allocateBlock(i);
    std::memcpy(block.data(), in.data() + pos, n3 * sizeof(TsdfVoxel));
    pos += n3 * sizeof(TsdfVoxel);
  }
  return layer;
}

void saveLayer(const Layer& layer, const std::string& path) {
  const std::vector<std::uint8_t> bytes = serializeLayer(layer);
  const std::string error = writeFileAtomically(path, bytes.data(), bytes.size());
  if (!error.empty()) throw MapIoError("TSDF map not saved: " + error);
}

void loadLayer(const std::string& path, Layer* layer) {
  std::vector<std::uint8_t> bytes;
  const std::string error = readRegularFile(path, kMaxTsdfFileBytes, &bytes);
  if (!error.empty()) throw MapIoError(error);
  Layer loaded = deserializeLayer(bytes, path);
  *layer = std::move(loaded);
}

std::size_t exportOctomap(const Layer& layer, const StateConfig& state, const std::string& path) {
  octomap::OcTree tree(layer.voxelSize());
  const float occ = state.occupied_distance_voxels * static_cast<float>(layer.voxelSize());
  std::size_t occupied = 0;
  for (const auto& kv : layer.blocks()) {
    const Block& b = *kv.second;
    for (std::size_t i = 0; i < b.voxelCount(); ++i) {
      const VoxelState s = voxelState(b.voxel(i), occ, state.min_weight);
      if (s == VoxelState::kUnknown) continue;
      const Vec3d c = layer.voxelCenter(layer.globalIndex(kv.first, i));
      const bool is_occ = s == VoxelState::kOccupied;
      occupied += is_occ;
      octomap::OcTreeNode* node = tree.updateNode(octomap::point3d(c.x(), c.y(), c.z()), is_occ);
      if (node) {
        node->setLogOdds(is_occ ? tree.getClampingThresMaxLog() : tree.getClampingThresMinLog());
      }
    }
  }
  tree.updateInnerOccupancy();
  const std::string error = writeFileAtomically(path, [&tree](const std::string& temp) {
    return tree.writeBinary(temp) ? std::string() : std::string("octomap writeBinary failed");
  });
  if (!error.empty()) throw MapIoError("OctoMap .bt not saved: " + error);
  return occupied;
}

}  // namespace me
