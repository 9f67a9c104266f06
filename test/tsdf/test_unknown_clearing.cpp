// clearUnknownAroundBase against a hand-built layer: exactly the unknown voxels inside the
// cylinder become free; observed voxels (occupied or free) and everything outside stay as they
// were.
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/tsdf/layer.h"
#include "marsupial_explorer/tsdf/unknown_clearing.h"

#include <gtest/gtest.h>

#include <cmath>

namespace me {
namespace {

constexpr float kMinWeight = 1e-4f;
constexpr float kOccupied = 0.05f;  // half a 0.1 m voxel

VoxelState stateOf(const Layer& layer, const Vec3i& g) {
  const TsdfVoxel* v = layer.voxel(g);
  return v ? voxelState(*v, kOccupied, kMinWeight) : VoxelState::kUnknown;
}

TEST(UnknownClearing, FreesOnlyUnknownVoxelsInsideTheCylinder) {
  Layer layer(Layer::Config{0.1, 8});
  // An observed rock voxel and an observed free voxel inside the region, and an observed floor.
  const Vec3i rock(5, 0, 5), air(-5, 0, 5);
  for (const Vec3i& g : {rock, air}) {
    layer.allocateBlock(layer.blockOfVoxel(g));
    layer.voxel(g)->weight = 3.0f;
  }
  layer.voxel(rock)->distance = 0.0f;
  layer.voxel(air)->distance = 0.3f;
  layer.setAllChanged(false);
  const Layer before = layer;

  UnknownClearingConfig c;
  c.radius_m = 1.0;
  c.z_min_m = 0.1;
  c.z_max_m = 0.8;
  const Vec3d base(0.0, 0.0, 0.0);
  const std::size_t cleared = clearUnknownAroundBase(&layer, base, c, kMinWeight, 0.3f);

  std::size_t inside = 0;
  for (int x = -15; x < 15; ++x) {
    for (int y = -15; y < 15; ++y) {
      for (int z = -3; z < 12; ++z) {
        const Vec3i g(x, y, z);
        const Vec3d p = layer.voxelCenter(g) - base;
        const bool in =
            std::hypot(p.x(), p.y()) <= c.radius_m && p.z() >= c.z_min_m && p.z() <= c.z_max_m;
        if (g == rock || g == air) {
          EXPECT_EQ(stateOf(layer, g), stateOf(before, g));  // observed: untouched
          EXPECT_EQ(layer.voxel(g)->weight, 3.0f);
          continue;
        }
        if (in) {
          ++inside;
          EXPECT_EQ(stateOf(layer, g), VoxelState::kFree) << g.transpose();
        } else {
          EXPECT_EQ(stateOf(layer, g), VoxelState::kUnknown) << g.transpose();
        }
      }
    }
  }
  EXPECT_EQ(cleared, inside);
  EXPECT_GT(inside, 1000u);  // π·1²·0.7 m³ at 0.1 m voxels ≈ 2200
  // The changed blocks are flagged for the next tsdf_blocks update.
  EXPECT_TRUE(layer.block(layer.blockOfVoxel(Vec3i(0, 0, 3)))->changed());
}

TEST(UnknownClearing, AFirstObservationOutweighsTheClearedValue) {
  Layer layer(Layer::Config{0.1, 8});
  UnknownClearingConfig c;
  c.radius_m = 0.5;
  clearUnknownAroundBase(&layer, Vec3d::Zero(), c, kMinWeight, 0.3f);
  TsdfVoxel* v = layer.voxel(Vec3i(0, 0, 3));
  ASSERT_NE(v, nullptr);
  EXPECT_FLOAT_EQ(v->weight, kMinWeight);
  // A weighted mean with one real observation (weight 1, distance 0) is that observation.
  const float w = v->weight + 1.0f;
  v->distance = (v->distance * v->weight + 0.0f * 1.0f) / w;
  v->weight = w;
  EXPECT_EQ(voxelState(*v, kOccupied, kMinWeight), VoxelState::kOccupied);
}

TEST(UnknownClearing, OffByDefaultAndRefusesBadInput) {
  Layer layer(Layer::Config{0.1, 8});
  EXPECT_EQ(
      clearUnknownAroundBase(&layer, Vec3d::Zero(), UnknownClearingConfig{}, kMinWeight, 0.3f), 0u);
  EXPECT_EQ(layer.blockCount(), 0u);
  UnknownClearingConfig c;
  c.radius_m = 1.0;
  EXPECT_THROW(clearUnknownAroundBase(&layer, Vec3d(std::nan(""), 0, 0), c, kMinWeight, 0.3f),
               std::invalid_argument);
  EXPECT_EQ(layer.blockCount(), 0u);
  c.z_max_m = c.z_min_m;
  EXPECT_THROW(c.validate(), ConfigError);
  c = UnknownClearingConfig{};
  c.radius_m = -1.0;
  EXPECT_THROW(c.validate(), ConfigError);
}

}  // namespace
}  // namespace me
