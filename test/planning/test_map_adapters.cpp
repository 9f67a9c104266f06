// The planner's map adapters against hand-built maps: GridTerrainMap (TraversabilityGrid) and
// TsdfVolumetricMap (TSDF layer) answer as a brute-force reading of the same cells and voxels.
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/polygon_raster.h"
#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/planning/grid_terrain_map.h"
#include "marsupial_explorer/planning/tsdf_volumetric_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace me {
namespace {

TraversabilityGrid makeGrid() {
  TraversabilityGrid g;
  g.header.frame_id = "map";
  g.geometry.origin_m = Vec2d(-2.0, -2.0);
  g.geometry.resolution_m = 0.1;
  g.geometry.size_x = 40;
  g.geometry.size_y = 40;
  g.origin_z_m = 0.25;
  g.allocate();
  for (int iy = 0; iy < 40; ++iy) {
    for (int ix = 0; ix < 40; ++ix) {
      const std::size_t i = g.index(ix, iy);
      if (ix == 5 && iy == 5) continue;  // one unknown cell
      g.elevation[i] = 0.01f * ix;
      g.traversability[i] = ix < 20 ? 1.0f : 0.2f;
    }
  }
  return g;
}

TEST(GridTerrainMap, GroundHeightIsTheCellElevationAboveTheOrigin) {
  const GridTerrainMap map(makeGrid());
  const auto h = map.groundHeight(-2.0 + 0.1 * 12 + 0.05, 0.0, 5.0);  // ix = 12
  ASSERT_TRUE(h.has_value());
  EXPECT_NEAR(*h, 0.25 + 0.12, 1e-6);
  // The unknown cell (5, 5) takes the mean of its known neighbours (ix 4..6 → 0.05 on average).
  const auto filled = map.groundHeight(-2.0 + 0.55, -2.0 + 0.55, 0.0);
  ASSERT_TRUE(filled.has_value());
  EXPECT_NEAR(*filled, 0.25 + 0.05, 1e-6);
  const GridTerrainMap no_fill(makeGrid(), 0.0);
  EXPECT_FALSE(no_fill.groundHeight(-2.0 + 0.55, -2.0 + 0.55, 0.0).has_value());
  EXPECT_FALSE(map.groundHeight(2.05, 0.0, 0.0).has_value());  // outside
  EXPECT_FALSE(map.groundHeight(std::nan(""), 0.0, 0.0).has_value());
}

TEST(GridTerrainMap, FootprintEqualsBruteForceOverCellCentres) {
  const TraversabilityGrid grid = makeGrid();
  const GridTerrainMap map(grid);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> xy(-1.2, 1.2), yaw(-M_PI, M_PI);
  for (int k = 0; k < 50; ++k) {
    PlanarPose pose;
    pose.position = Vec3d(xy(rng), xy(rng), 0.0);
    pose.yaw = yaw(rng);
    const auto corners =
        footprintRectangle(pose.position.x(), pose.position.y(), pose.yaw, 0.99, 0.67);
    double sum = 0.0;
    int known = 0, cells = 0;
    for (int iy = 0; iy < 40; ++iy) {
      for (int ix = 0; ix < 40; ++ix) {
        if (!pointInConvexPolygon(grid.geometry.cellCenter(ix, iy), corners.data(), 4)) continue;
        ++cells;
        const float t = grid.traversability[grid.index(ix, iy)];
        if (std::isfinite(t)) sum += t, ++known;
      }
    }
    const FootprintStats s = map.geometricFootprint(pose, 0.99, 0.67);
    ASSERT_EQ(static_cast<int>(s.cell_count), cells) << "pose " << k;
    EXPECT_NEAR(s.trav_avg, sum / known, 1e-6);
    EXPECT_NEAR(s.unknown_fraction, 1.0 - static_cast<double>(known) / cells, 1e-6);
  }
}

TEST(GridTerrainMap, RefusesAGridWhoseLayersDoNotMatch) {
  TraversabilityGrid g = makeGrid();
  g.risk.pop_back();
  EXPECT_THROW(GridTerrainMap{g}, std::invalid_argument);
}

// A floor of occupied voxels at z in [0, 0.1) carrying T^s = 0.3 where x < 0 and 0.9 where x >= 0,
// observed free space above it up to z = 2, over x, y in [-3.2, 3.2).
Layer makeFloorLayer() {
  Layer layer(Layer::Config{0.1, 8});
  for (int gx = -32; gx < 32; ++gx) {
    for (int gy = -32; gy < 32; ++gy) {
      for (int gz = 0; gz < 20; ++gz) {
        const Vec3i g(gx, gy, gz);
        Block& b = layer.allocateBlock(layer.blockOfVoxel(g));
        (void)b;
        TsdfVoxel* v = layer.voxel(g);
        v->weight = 5.0f;
        v->distance = gz == 0 ? 0.0f : 0.1f * gz;
        if (gz == 0) {
          v->traversability = gx < 0 ? 0.3f : 0.9f;
          v->traversability_weight = 5.0f;
        }
      }
    }
  }
  return layer;
}

TEST(TsdfVolumetricMap, SemanticFootprintAveragesTheFloorUnderTheBody) {
  const Layer layer = makeFloorLayer();
  const TsdfVolumetricMap map(layer, TsdfVolumetricMap::Config{});
  PlanarPose left, right, straddle;
  left.position = Vec3d(-1.5, 0.0, 0.6);
  right.position = Vec3d(1.5, 0.0, 0.6);
  straddle.position = Vec3d(0.0, 0.0, 0.6);
  EXPECT_NEAR(map.semanticFootprint(left, 0.99, 0.67).trav_avg, 0.3, 1e-5);
  EXPECT_NEAR(map.semanticFootprint(right, 0.99, 0.67).trav_avg, 0.9, 1e-5);
  const FootprintStats s = map.semanticFootprint(straddle, 0.99, 0.67);
  EXPECT_GT(s.trav_avg, 0.4);
  EXPECT_LT(s.trav_avg, 0.8);
  EXPECT_FLOAT_EQ(s.unknown_fraction, 0.0f);
  // Floating far above the floor: the band holds no occupied voxel.
  PlanarPose high = right;
  high.position.z() = 1.8;
  EXPECT_FLOAT_EQ(map.semanticFootprint(high, 0.99, 0.67).unknown_fraction, 1.0f);
}

TEST(TsdfVolumetricMap, CollisionChecksSeeTheFloorAndUnknownSpace) {
  const Layer layer = makeFloorLayer();
  const TsdfVolumetricMap map(layer, TsdfVolumetricMap::Config{});
  EXPECT_TRUE(map.isFree(Vec3d(0.0, 0.0, 0.8), 0.3));
  EXPECT_FALSE(map.isFree(Vec3d(0.0, 0.0, 0.2), 0.3));  // reaches the floor
  EXPECT_FALSE(map.isFree(Vec3d(0.0, 0.0, 3.0), 0.3));  // unknown counts as occupied
  EXPECT_FALSE(map.isFree(Vec3d(std::nan(""), 0.0, 0.8), 0.3));
  EXPECT_TRUE(map.isSegmentFree(Vec3d(-2, 0, 0.8), Vec3d(2, 0, 0.8), 0.3));
  EXPECT_FALSE(map.isSegmentFree(Vec3d(-2, 0, 0.8), Vec3d(2, 0, -0.5), 0.3));
}

TEST(TsdfVolumetricMap, FrustumCountsAreTheMapQueries) {
  const Layer layer = makeFloorLayer();
  TsdfVolumetricMap::Config config;
  const TsdfVolumetricMap map(layer, config);
  const Transform T_W_S = makeTransformXyzYaw(0.0, 0.0, 1.0, 0.3);
  const FrustumCounts direct = map.queries().frustum(T_W_S, config.frustum);
  const FrustumCounts counts = map.frustumCounts(T_W_S);
  EXPECT_EQ(counts, direct);
  EXPECT_GT(counts.free, 0u);
  EXPECT_GT(counts.occupied, 0u);
  EXPECT_GT(counts.unknown, 0u);  // the frustum reaches past the mapped region
}

TEST(TsdfVolumetricMap, RevisionChangesOnlyNearChangedBlocks) {
  Layer layer = makeFloorLayer();
  TsdfVolumetricMap map(layer, TsdfVolumetricMap::Config{});
  const Vec3d near(0.0, 0.0, 0.5), far(40.0, 0.0, 0.5);
  const auto near0 = map.revision(near, 3.0), far0 = map.revision(far, 3.0);
  EXPECT_EQ(map.revision(near, 3.0), near0);  // no change, same answer
  map.markChanged({layer.blockOfVoxel(layer.voxelIndex(Vec3d(1.0, 1.0, 0.0)))});
  const auto near1 = map.revision(near, 3.0);
  EXPECT_NE(near1, near0);
  EXPECT_EQ(map.revision(far, 3.0), far0);
  map.markAllChanged();
  EXPECT_NE(map.revision(far, 3.0), far0);
  EXPECT_NE(map.revision(near, 3.0), near1);
}

// The memo is exact: over a random sequence of map changes (voxels turning occupied, free or
// unknown, new blocks) a memoising map answers every frustum and collision query exactly like a
// map that walks the voxels each time — including queries repeated from before a change.
TEST(TsdfVolumetricMap, MemoisedAnswersEqualFreshOnesAfterAnyChanges) {
  Layer layer = makeFloorLayer();
  TsdfVolumetricMap::Config memo_config, plain_config;
  memo_config.memoize = true;
  plain_config.memoize = false;
  TsdfVolumetricMap memo(layer, memo_config);
  const TsdfVolumetricMap plain(layer, plain_config);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> xy(-3.5, 3.5), z(0.3, 1.8), yaw(-M_PI, M_PI);
  std::vector<Transform> poses;
  std::vector<std::pair<Vec3d, Vec3d>> segments;
  for (int i = 0; i < 12; ++i) {
    poses.push_back(makeTransformXyzYaw(xy(rng), xy(rng), z(rng), yaw(rng)));
    segments.emplace_back(Vec3d(xy(rng), xy(rng), z(rng)), Vec3d(xy(rng), xy(rng), z(rng)));
  }
  std::uniform_int_distribution<int> gxy(-40, 39), gz(-2, 22), kind(0, 2);
  std::size_t compared = 0, changed_states = 0;
  for (int round = 0; round < 8; ++round) {
    for (std::size_t i = 0; i < poses.size(); ++i) {
      ASSERT_EQ(memo.frustumCounts(poses[i]), plain.frustumCounts(poses[i])) << "round " << round;
      const auto& [a, b] = segments[i];
      ASSERT_EQ(memo.isSegmentFree(a, b, 0.3), plain.isSegmentFree(a, b, 0.3)) << "round " << round;
      ASSERT_EQ(memo.isFree(a, 0.3), plain.isFree(a, 0.3)) << "round " << round;
      compared += 3;
    }
    // Change a cluster of voxels: a wall appears, a region is carved free, or is forgotten.
    std::vector<Vec3i> blocks;
    const Vec3i c(gxy(rng), gxy(rng), gz(rng));
    const int k = kind(rng);
    for (int dx = -3; dx <= 3; ++dx) {
      for (int dy = -3; dy <= 3; ++dy) {
        for (int dz = -3; dz <= 3; ++dz) {
          const Vec3i g = c + Vec3i(dx, dy, dz);
          layer.allocateBlock(layer.blockOfVoxel(g));
          TsdfVoxel* v = layer.voxel(g);
          v->distance = k == 0 ? 0.0f : 0.3f;
          v->weight = k == 2 ? 0.0f : 5.0f;
          blocks.push_back(layer.blockOfVoxel(g));
          ++changed_states;
        }
      }
    }
    memo.markChanged(blocks);
  }
  EXPECT_GT(compared, 250u);
  EXPECT_GT(changed_states, 0u);
  const auto stats = memo.memoStats();
  EXPECT_GT(stats.frustum_hits, 0u);  // the memo was exercised, not bypassed
  EXPECT_GT(stats.frusta_invalidated + stats.collisions_invalidated, 0u);
}

TEST(TsdfVolumetricMap, SurfaceHeightIsTheTopOfTheFloorUnderFreeSpace) {
  const Layer layer = makeFloorLayer();
  const TsdfVolumetricMap map(layer, TsdfVolumetricMap::Config{});
  const auto h = map.surfaceHeight(0.55, -1.25, 1.5);
  ASSERT_TRUE(h.has_value());
  EXPECT_NEAR(*h, 0.1, 1e-9);                                     // floor voxels fill z in [0, 0.1)
  EXPECT_FALSE(map.surfaceHeight(0.55, -1.25, 5.5).has_value());  // unknown column above: too far
  EXPECT_FALSE(map.surfaceHeight(10.0, 0.0, 1.0).has_value());    // outside the map
  EXPECT_FALSE(map.surfaceHeight(std::nan(""), 0.0, 1.0).has_value());
}

TEST(TsdfVolumetricMap, ConfigIsValidated) {
  const Layer layer = makeFloorLayer();
  TsdfVolumetricMap::Config c;
  c.revision_cell_m = 0.0;
  EXPECT_THROW(TsdfVolumetricMap(layer, c), ConfigError);
  c = TsdfVolumetricMap::Config{};
  c.band_below_m = 0.1;  // below band_above_m
  EXPECT_THROW(TsdfVolumetricMap(layer, c), ConfigError);
}

}  // namespace
}  // namespace me
