// TsdfMirror against foreign or out-of-domain updates: a full map of another geometry is refused
// unless the mirror is told to follow it; bad voxel values and block indices are dropped, counted,
// and the rest of the update is applied.
#include "marsupial_explorer/tsdf/map_io.h"
#include "marsupial_explorer/tsdf/tsdf_mirror.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace me {
namespace {

/// A layer of `blocks` blocks along x, every voxel observed free at 0.3 m with T^s = 0.8.
Layer sourceLayer(const Layer::Config& config, int blocks) {
  Layer layer(config);
  for (int b = 0; b < blocks; ++b) {
    Block& block = layer.allocateBlock(Vec3i(b, 0, 0));
    for (std::size_t i = 0; i < block.voxelCount(); ++i) {
      block.voxel(i) = TsdfVoxel{0.3f, 2.f, 0.8f, 1.f};
    }
  }
  return layer;
}

TEST(TsdfMirrorGeometry, AForeignFullMapIsRefusedAndLaterRealUpdatesStillApply) {
  TsdfMirror mirror(TsdfMirror::Config{Layer::Config{0.1, 8}});
  Layer real = sourceLayer(Layer::Config{0.1, 8}, 2);
  mirror.apply(extractBlocks(&real, true, true));
  const Layer before = mirror.layer();

  Layer foreign = sourceLayer(Layer::Config{0.2, 8}, 3);
  try {
    mirror.apply(extractBlocks(&foreign, true, false));
    ADD_FAILURE() << "a full map of 0.2 m voxels re-configured the 0.1 m mirror";
  } catch (const MapIoError& e) {
    EXPECT_NE(std::string(e.what()).find("accept_geometry_change"), std::string::npos) << e.what();
  }
  VoxelBlockArray other_n = extractBlocks(&real, true, false);
  other_n.voxels_per_side = 16;
  EXPECT_THROW(mirror.apply(other_n), MapIoError);
  EXPECT_EQ(mirror.stats().geometry_changes_refused, 2u);
  EXPECT_TRUE(mirror.layer() == before);
  EXPECT_DOUBLE_EQ(mirror.layer().voxelSize(), 0.1);

  real.allocateBlock(Vec3i(5, 5, 5)).voxel(0) = TsdfVoxel{-0.05f, 1.f, 0.2f, 1.f};
  mirror.apply(extractBlocks(&real, false, true));  // the real source's next update
  EXPECT_TRUE(mirror.layer() == real);
}

TEST(TsdfMirrorGeometry, TheFirstGeometryIsTheConfiguredOneNotTheFirstMessages) {
  TsdfMirror mirror(TsdfMirror::Config{Layer::Config{0.1, 8}});
  Layer foreign = sourceLayer(Layer::Config{0.2, 8}, 1);
  EXPECT_THROW(mirror.apply(extractBlocks(&foreign, true, false)), MapIoError);
  EXPECT_EQ(mirror.layer().blockCount(), 0u);
  EXPECT_DOUBLE_EQ(mirror.layer().voxelSize(), 0.1);
  EXPECT_EQ(mirror.updatesApplied(), 0u);
}

TEST(TsdfMirrorGeometry, AMirrorConfiguredToFollowTakesTheNewGeometry) {
  TsdfMirror::Config config{Layer::Config{0.1, 8}};
  config.accept_geometry_change = true;
  TsdfMirror mirror(config);
  Layer other = sourceLayer(Layer::Config{0.2, 16}, 2);
  mirror.apply(extractBlocks(&other, true, false));
  EXPECT_TRUE(mirror.layer() == other);
  EXPECT_EQ(mirror.stats().geometry_changes_refused, 0u);
  // Still validated: a full map of NaN voxels or N = 3 is refused.
  VoxelBlockArray bad = extractBlocks(&other, true, false);
  bad.voxel_size_m = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(mirror.apply(bad), MapIoError);
  bad.voxel_size_m = 0.2f;
  bad.voxels_per_side = 3;
  EXPECT_THROW(mirror.apply(bad), MapIoError);
  EXPECT_TRUE(mirror.layer() == other);
}

TEST(TsdfMirrorGeometry, ANanVoxelSizeIsAMismatchNotAMatch) {
  TsdfMirror mirror(TsdfMirror::Config{Layer::Config{0.1, 8}});
  Layer real = sourceLayer(Layer::Config{0.1, 8}, 1);
  VoxelBlockArray update = extractBlocks(&real, false, false);
  update.voxel_size_m = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(mirror.apply(update), MapIoError);
  EXPECT_EQ(mirror.layer().blockCount(), 0u);
}

TEST(TsdfMirrorDomain, OutOfDomainVoxelValuesAreDroppedAndCounted) {
  TsdfMirror mirror(TsdfMirror::Config{Layer::Config{0.1, 8}});
  Layer real = sourceLayer(Layer::Config{0.1, 8}, 1);
  Block& b = *real.block(Vec3i(0, 0, 0));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  b.voxel(0).distance = nan;
  b.voxel(1).distance = inf;
  b.voxel(2).weight = -1.f;
  b.voxel(3).weight = nan;
  b.voxel(4).traversability = 5.f;  // T^g = 5
  b.voxel(5).traversability = -0.1f;
  b.voxel(6).traversability_weight = -2.f;
  b.voxel(7).traversability = nan;  // no T^s: valid
  b.voxel(7).traversability_weight = 0.f;
  const std::vector<Vec3i> written = mirror.apply(extractBlocks(&real, false, false));
  EXPECT_EQ(written.size(), 1u);
  EXPECT_EQ(mirror.stats().voxels_dropped, 4u);
  EXPECT_EQ(mirror.stats().traversability_dropped, 3u);
  const Block& m = *mirror.layer().block(Vec3i(0, 0, 0));
  for (std::size_t i = 0; i < 4; ++i) EXPECT_TRUE(m.voxel(i) == TsdfVoxel{}) << i;
  for (std::size_t i = 4; i < 7; ++i) {
    EXPECT_TRUE(std::isnan(m.voxel(i).traversability)) << i;
    EXPECT_EQ(m.voxel(i).traversability_weight, 0.f) << i;
    EXPECT_EQ(m.voxel(i).distance, 0.3f) << i;  // the geometry is kept
    EXPECT_EQ(m.voxel(i).weight, 2.f) << i;
  }
  EXPECT_TRUE(m.voxel(7) == b.voxel(7));
  for (std::size_t i = 8; i < m.voxelCount(); ++i) EXPECT_TRUE(m.voxel(i) == b.voxel(i)) << i;
}

TEST(TsdfMirrorDomain, OutOfRangeBlockIndicesAreDroppedAndTheRestApplied) {
  TsdfMirror mirror(TsdfMirror::Config{Layer::Config{0.1, 8}});
  const int max = static_cast<int>(TsdfMirror::maxBlockIndex(8));
  Layer real = sourceLayer(Layer::Config{0.1, 8}, 2);
  real.allocateBlock(Vec3i(max, -max, 0));  // the edge of the range: kept
  VoxelBlockArray update = extractBlocks(&real, false, false);
  const std::vector<std::uint8_t> data = update.blocks.front().data;
  update.blocks.push_back(VoxelBlockData{Vec3i(max + 1, 0, 0), data});
  update.blocks.push_back(VoxelBlockData{Vec3i(0, std::numeric_limits<int>::min(), 0), data});
  update.blocks.push_back(VoxelBlockData{Vec3i(0, 0, std::numeric_limits<int>::max()), data});
  const std::vector<Vec3i> written = mirror.apply(update);
  EXPECT_EQ(written.size(), 3u);
  EXPECT_EQ(mirror.stats().blocks_dropped, 3u);
  EXPECT_TRUE(mirror.layer() == real);
}

}  // namespace
}  // namespace me
