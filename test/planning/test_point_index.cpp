// The kd-tree's radius search against testing every point.
#include "marsupial_explorer/planning/point_index.h"

#include <gtest/gtest.h>

#include <random>

namespace me {
namespace {

TEST(PointIndex, RadiusSearchEqualsBruteForce) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::vector<Vec3d> points(800);
  for (auto& p : points) p = Vec3d(u(rng), u(rng), 0.1 * u(rng));
  const PointIndex index(points);
  for (int k = 0; k < 200; ++k) {
    const Vec3d q(u(rng), u(rng), 0.0);
    const auto fast = index.radiusSearch(q, 1.6, 11);
    const auto slow = bruteForceRadiusSearch(points, q, 1.6, 11);
    ASSERT_EQ(fast.size(), slow.size()) << "query " << k;
    for (std::size_t i = 0; i < fast.size(); ++i) {
      // Same distances in the same order (ties may swap indices).
      EXPECT_NEAR((points[fast[i]] - q).norm(), (points[slow[i]] - q).norm(), 1e-12);
    }
  }
  EXPECT_TRUE(bruteForceRadiusSearch({}, Vec3d::Zero(), 1.0, 5).empty());
}

}  // namespace
}  // namespace me
