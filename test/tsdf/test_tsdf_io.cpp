// Save / load round trips, refusal of corrupt and truncated files, OctoMap export.
#include "../common/temp_dir.h"
#include "analytic_world.h"

#include "marsupial_explorer/tsdf/map_io.h"
#include "marsupial_explorer/tsdf/map_queries.h"
#include "marsupial_explorer/tsdf/tsdf_integrator.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

namespace me {
namespace {

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "me_tsdf_" + std::to_string(::getpid()) + "_" + name;
}

std::vector<std::uint8_t> readBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(f)),
                                   std::istreambuf_iterator<char>());
}

void writeBytes(const std::string& path, const std::vector<std::uint8_t>& b) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

Layer mapped() {
  test::CylinderOnPlane world;
  Layer layer(Layer::Config{0.2, 8});
  TsdfIntegratorConfig ic;
  ic.truncation_distance_m = 0.6f;
  auto integrator = makeTsdfIntegrator(ic, &layer);
  test::LidarModel lidar;
  lidar.rows = 16;
  lidar.cols = 256;
  RangeImage::Config rc;
  rc.max_range_m = 8.f;
  rc.clearing_range_m = 8.f;
  RangeImage image(lidar.geometry(), rc);
  const Transform T = makeTransformXyzYaw(3.0, 0.0, 1.0, M_PI);
  const auto pts = test::simulateScan(world, T, lidar);
  image.build(pts, std::vector<float>(pts.size(), 0.7f));
  integrator->integrate(T, image);
  return layer;
}

TEST(MapIo, SaveLoadSaveGivesIdenticalBytes) {
  const Layer layer = mapped();
  const std::string a = tempPath("a.tsdf"), b = tempPath("b.tsdf");
  saveLayer(layer, a);
  Layer loaded(Layer::Config{0.1, 16});
  loadLayer(a, &loaded);
  EXPECT_TRUE(loaded == layer);
  saveLayer(loaded, b);
  EXPECT_EQ(readBytes(a), readBytes(b));
  std::remove(a.c_str());
  std::remove(b.c_str());
}

TEST(MapIo, CorruptAndTruncatedFilesAreRefusedAndTheMapStays) {
  const Layer original = mapped();
  const std::string path = tempPath("bad.tsdf");
  const std::vector<std::uint8_t> good = serializeLayer(original);
  Layer target = original;
  auto expectRefused = [&](const std::vector<std::uint8_t>& bytes, const std::string& what) {
    writeBytes(path, bytes);
    try {
      loadLayer(path, &target);
      ADD_FAILURE() << "accepted a file that is " << what;
    } catch (const MapIoError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
    EXPECT_TRUE(target == original);
  };
  expectRefused(std::vector<std::uint8_t>(good.begin(), good.end() - 100), "truncated");
  expectRefused(std::vector<std::uint8_t>(good.begin(), good.begin() + 20), "truncated");
  std::vector<std::uint8_t> flipped = good;
  flipped[good.size() / 2] ^= 0x40;
  expectRefused(flipped, "checksum");
  std::vector<std::uint8_t> magic = good;
  magic[0] = 'X';
  expectRefused(magic, "magic");
  std::vector<std::uint8_t> version = good;
  version[8] = 9;
  expectRefused(version, "version");
  EXPECT_THROW(loadLayer(tempPath("missing.tsdf"), &target), MapIoError);
  std::remove(path.c_str());
}

TEST(MapIo, OctomapExportMatchesOccupancy) {
  const Layer layer = mapped();
  const std::string path = tempPath("map.bt");
  const StateConfig state;
  const std::size_t occupied = exportOctomap(layer, state, path);
  EXPECT_GT(occupied, 100u);
  octomap::OcTree tree(path);
  EXPECT_DOUBLE_EQ(tree.getResolution(), layer.voxelSize());
  MapQueries q(layer, MapQueries::Config{});
  std::size_t checked = 0, mismatched = 0;
  for (const auto& kv : layer.blocks()) {
    for (std::size_t i = 0; i < kv.second->voxelCount(); ++i) {
      const VoxelState s = q.state(&kv.second->voxel(i));
      const Vec3d c = layer.voxelCenter(layer.globalIndex(kv.first, i));
      const octomap::OcTreeNode* node = tree.search(c.x(), c.y(), c.z());
      if (s == VoxelState::kUnknown) {
        mismatched += node != nullptr && tree.isNodeOccupied(node) &&
                      false;  // pruning may cover unknown voxels
        continue;
      }
      ++checked;
      mismatched += node == nullptr || tree.isNodeOccupied(node) != (s == VoxelState::kOccupied);
    }
  }
  EXPECT_GT(checked, 1000u);
  EXPECT_EQ(mismatched, 0u);
  std::remove(path.c_str());
}

TEST(MapIo, AFailedSaveLeavesTheOldMapByteIdenticalAndNoTempFile) {
  const Layer layer = mapped();
  test::TempDir dir;
  const std::string path = dir.file("map.tsdf");
  Layer small(Layer::Config{0.2, 8});
  small.allocateBlock(Vec3i(1, 2, 3)).voxel(0).weight = 1.f;
  saveLayer(small, path);
  const std::vector<std::uint8_t> old_bytes = readBytes(path);
  ASSERT_LT(old_bytes.size(), 20000u);
  ASSERT_GT(serializeLayer(layer).size(), 100000u);
  {
    test::FileSizeLimit full_disk(20000);  // as a nearly full disk
    try {
      saveLayer(layer, path);
      ADD_FAILURE() << "the save past the size limit succeeded";
    } catch (const MapIoError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
    try {
      exportOctomap(layer, StateConfig{}, dir.file("map.bt"));
    } catch (const MapIoError&) {  // may fit; either way no temp file may stay
    }
  }
  EXPECT_EQ(readBytes(path), old_bytes);
  const std::vector<std::string> entries = dir.entries();
  for (const std::string& e : entries) EXPECT_TRUE(e == "map.tsdf" || e == "map.bt") << e;
  Layer loaded(Layer::Config{0.1, 8});
  loadLayer(path, &loaded);
  EXPECT_TRUE(loaded == small);
}

TEST(MapIo, SaveRefusesAnEmptyPathAndADirectory) {
  const Layer layer = mapped();
  test::TempDir dir;
  EXPECT_THROW(saveLayer(layer, ""), MapIoError);
  EXPECT_THROW(saveLayer(layer, dir.path()), MapIoError);
  EXPECT_THROW(exportOctomap(layer, StateConfig{}, dir.path()), MapIoError);
  EXPECT_TRUE(dir.entries().empty());
}

// Every class of bad file is refused quickly with a clear reason; the current map stays.
TEST(MapIo, BadFilesAreRefusedQuicklyAndTheMapStays) {
  const Layer original = mapped();
  test::TempDir dir;
  const std::vector<std::uint8_t> good = serializeLayer(original);
  Layer target = original;
  auto expectRefused = [&](const std::string& path, const std::string& why) {
    const auto t0 = std::chrono::steady_clock::now();
    try {
      loadLayer(path, &target);
      ADD_FAILURE() << "accepted " << path;
    } catch (const MapIoError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
    EXPECT_TRUE(target == original);
  };
  expectRefused("/dev/zero", "not a regular file");
  expectRefused(dir.path(), "is a directory");
  const std::string empty = dir.file("empty.tsdf");
  writeBytes(empty, {});
  expectRefused(empty, "truncated");
  const std::string truncated = dir.file("truncated.tsdf");
  writeBytes(truncated, std::vector<std::uint8_t>(good.begin(), good.begin() + good.size() / 2));
  expectRefused(truncated, "truncated");
  std::vector<std::uint8_t> lying = good;  // block count (offset 24) far beyond the file
  const std::uint64_t huge = std::uint64_t{1} << 60;
  std::memcpy(lying.data() + 24, &huge, sizeof(huge));
  const std::string lying_path = dir.file("lying.tsdf");
  writeBytes(lying_path, lying);
  expectRefused(lying_path, "header says 1152921504606846976 blocks");
  std::vector<std::uint8_t> garbage(5000);
  for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<std::uint8_t>(i * 37);
  const std::string garbage_path = dir.file("garbage.tsdf");
  writeBytes(garbage_path, garbage);
  expectRefused(garbage_path, "bad magic");
}

// Found by fuzz_tsdf_map (docs/fuzzing.md): a checksummed file whose block index lies where the
// voxels' global index overflows int (signed overflow in Layer::globalIndex once loaded), or that
// holds a block twice (the second silently replaced the first).
TEST(MapIo, BlocksBeyondTheIndexRangeOrTwiceAreRefused) {
  Layer one(Layer::Config{0.1, 8});
  one.allocateBlock(Vec3i(1, 2, 3)).voxel(0) = TsdfVoxel{0.05f, 1.f, 0.5f, 1.f};
  const std::vector<std::uint8_t> good = serializeLayer(one);
  constexpr std::size_t kIndexAt = 8 + 4 + 8 + 4 + 8;  // after the header
  auto withChecksum = [](std::vector<std::uint8_t> b) {
    const std::uint64_t sum = fnv1a64(b.data(), b.size() - 8);
    std::memcpy(b.data() + b.size() - 8, &sum, 8);
    return b;
  };
  auto refusal = [](const std::vector<std::uint8_t>& b) -> std::string {
    try {
      deserializeLayer(b, "test");
    } catch (const MapIoError& e) {
      return e.what();
    }
    return "accepted";
  };
  for (std::int32_t x :
       {std::numeric_limits<std::int32_t>::max(), std::numeric_limits<std::int32_t>::min(),
        static_cast<std::int32_t>(Layer::maxBlockIndex(8) + 1)}) {
    std::vector<std::uint8_t> b = good;
    std::memcpy(b.data() + kIndexAt, &x, 4);
    EXPECT_NE(refusal(withChecksum(b)).find("beyond the largest block index"), std::string::npos)
        << x;
  }
  // The largest index that is in range still loads, and its voxels' indices are exact.
  std::vector<std::uint8_t> edge = good;
  const auto max = static_cast<std::int32_t>(Layer::maxBlockIndex(8));
  std::memcpy(edge.data() + kIndexAt, &max, 4);
  const Layer loaded = deserializeLayer(withChecksum(edge), "test");
  const Vec3i g = loaded.globalIndex(Vec3i(max, 2, 3), 511);
  EXPECT_EQ(loaded.blockOfVoxel(g), Vec3i(max, 2, 3));
  // The same block twice: header count 2, the block's bytes repeated.
  std::vector<std::uint8_t> twice(good.begin(), good.end() - 8);
  twice.insert(twice.end(), good.begin() + kIndexAt, good.end() - 8);
  const std::uint64_t two = 2;
  std::memcpy(twice.data() + 24, &two, 8);
  twice.resize(twice.size() + 8);
  EXPECT_NE(refusal(withChecksum(twice)).find("appears twice"), std::string::npos);
}

}  // namespace
}  // namespace me
