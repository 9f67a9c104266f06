// Real data: ../shared/data/real/flat_ground_noisy.pcd (a real, flat ground patch) mapped at
// 0.1 m: every known cell within 3 cm of the median height, slope < 3 degrees on >= 95 %.
#include "marsupial_explorer/common/cloud_file.h"
#include "marsupial_explorer/elevation/cloud_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace me {
namespace {

TEST(ElevationRealData, FlatGroundNoisyIsFlat) {
  const CloudFile cloud = loadCloudFile(std::string(ME_SHARED_DATA_DIR) + "/flat_ground_noisy.pcd");
  const std::vector<Vec3f>& points = cloud.points;
  ASSERT_EQ(points.size(), 56423u);
  ElevationParams params;
  loadParametersYaml(std::string(ME_SOURCE_DIR) + "/config/ground/elevation.yaml", &params);
  params.map.resolution_m = 0.1;
  // This recording's per-point height noise is 2.6 cm (sigma of the points in a 0.1 m cell),
  // not the 1 cm of the robot's LiDAR: tell the noise model, as `--set noise_base_m=0.03` would.
  params.map.noise_base_m = 0.03;
  const CloudMap cm = buildMapFromCloud(points, params, CloudExtent{}, std::nullopt);
  EXPECT_EQ(cm.stats.received, points.size());
  EXPECT_EQ(cm.stats.outside_map, 0u);
  TraversabilityGrid g;
  cm.map->toGrid(&g);
  std::vector<float> heights;
  std::size_t slope_known = 0, slope_ok = 0;
  for (std::size_t i = 0; i < g.cellCount(); ++i) {
    if (!std::isnan(g.elevation[i])) heights.push_back(g.elevation[i]);
    if (!std::isnan(g.slope_rad[i])) {
      ++slope_known;
      slope_ok += g.slope_rad[i] < 3.0 * M_PI / 180.0;
    }
  }
  ASSERT_GT(heights.size(), 100u);
  std::vector<float> sorted = heights;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const float median = sorted[sorted.size() / 2];
  for (float h : heights) EXPECT_NEAR(h, median, 0.03);
  ASSERT_GT(slope_known, heights.size() / 2);
  EXPECT_GE(double(slope_ok) / slope_known, 0.95) << slope_ok << " of " << slope_known;
}

}  // namespace
}  // namespace me
