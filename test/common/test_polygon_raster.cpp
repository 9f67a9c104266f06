// Polygon rasterization against a brute-force point-in-polygon test over the same grid.
#include "marsupial_explorer/common/polygon_raster.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

namespace me {
namespace {

double distanceToSegment(const Vec2d& p, const Vec2d& a, const Vec2d& b) {
  const Vec2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

// Cells inside by brute force; cells within 1e-9 m of the boundary are ambiguous and excluded
// from both sides of the comparison.
void compareWithBruteForce(const GridGeometry& grid, const Polygon2d& poly) {
  std::set<std::pair<int, int>> fast;
  for (const auto& s : rasterizeConvexPolygon(grid, poly)) {
    for (int ix = s.ix_begin; ix < s.ix_end; ++ix) {
      ASSERT_TRUE(grid.contains(ix, s.iy)) << ix << "," << s.iy;
      ASSERT_TRUE(fast.insert({ix, s.iy}).second) << "cell visited twice";
    }
  }
  for (int iy = 0; iy < grid.size_y; ++iy) {
    for (int ix = 0; ix < grid.size_x; ++ix) {
      const Vec2d c = grid.cellCenter(ix, iy);
      double d = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < poly.size(); ++i) {
        d = std::min(d, distanceToSegment(c, poly[i], poly[(i + 1) % poly.size()]));
      }
      if (d < 1e-9) continue;
      const bool inside = pointInConvexPolygon(c, poly.data(), poly.size());
      EXPECT_EQ(inside, fast.count({ix, iy}) == 1) << "cell " << ix << "," << iy;
    }
  }
}

Polygon2d randomConvexPolygon(std::mt19937& rng, const Vec2d& center, double radius) {
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI);
  std::uniform_int_distribution<int> count(3, 9);
  std::uniform_real_distribution<double> stretch(0.3, 1.0);
  std::vector<double> angles(count(rng));
  for (auto& a : angles) a = angle(rng);
  std::sort(angles.begin(), angles.end());
  angles.erase(std::unique(angles.begin(), angles.end()), angles.end());
  const double sx = radius, sy = radius * stretch(rng), rot = angle(rng);
  const Eigen::Rotation2Dd R(rot);
  Polygon2d poly;
  for (double a : angles) poly.push_back(center + R * Vec2d(sx * std::cos(a), sy * std::sin(a)));
  return poly;
}

class RasterTest : public ::testing::TestWithParam<double> {};

TEST_P(RasterTest, RandomRotatedRectanglesMatchBruteForce) {
  std::mt19937 rng(42);
  GridGeometry grid;
  grid.resolution_m = GetParam();
  grid.origin_m = Vec2d(-1.3, 0.7);
  grid.size_x = static_cast<int>(4.0 / grid.resolution_m);
  grid.size_y = static_cast<int>(3.0 / grid.resolution_m);
  std::uniform_real_distribution<double> pos(-2.5, 4.5), yaw(-M_PI, M_PI), ext(0.05, 2.5);
  for (int i = 0; i < 200; ++i) {
    const auto r = footprintRectangle(pos(rng), pos(rng), yaw(rng), ext(rng), ext(rng));
    compareWithBruteForce(grid, Polygon2d(r.begin(), r.end()));
  }
}

TEST_P(RasterTest, RandomConvexPolygonsMatchBruteForceInBothWindings) {
  std::mt19937 rng(7);
  GridGeometry grid;
  grid.resolution_m = GetParam();
  grid.origin_m = Vec2d(0.25, -2.0);
  grid.size_x = static_cast<int>(3.0 / grid.resolution_m);
  grid.size_y = static_cast<int>(3.5 / grid.resolution_m);
  std::uniform_real_distribution<double> pos(-1.0, 4.5), rad(0.02, 2.0);
  for (int i = 0; i < 200; ++i) {
    Polygon2d poly = randomConvexPolygon(rng, Vec2d(pos(rng), pos(rng)), rad(rng));
    if (!isConvexPolygon(poly.data(), poly.size())) continue;  // 3 nearly collinear angles
    compareWithBruteForce(grid, poly);
    std::reverse(poly.begin(), poly.end());
    compareWithBruteForce(grid, poly);
  }
}

INSTANTIATE_TEST_SUITE_P(Resolutions, RasterTest, ::testing::Values(0.02, 0.04, 0.1, 0.33));

TEST(Raster, PolygonWhollyOutsideGridGivesNothing) {
  GridGeometry grid{Vec2d(0, 0), 0.1, 10, 10};
  const auto r = footprintRectangle(5.0, 5.0, 0.3, 1.0, 0.5);
  EXPECT_TRUE(rasterizeConvexPolygon(grid, Polygon2d(r.begin(), r.end())).empty());
  const auto left = footprintRectangle(-2.0, 0.5, 0.0, 1.0, 0.5);
  EXPECT_TRUE(rasterizeConvexPolygon(grid, Polygon2d(left.begin(), left.end())).empty());
}

TEST(Raster, PolygonCoveringGridGivesEveryCell) {
  GridGeometry grid{Vec2d(0, 0), 0.1, 10, 7};
  const auto r = footprintRectangle(0.5, 0.35, 0.0, 5.0, 5.0);
  const auto spans = rasterizeConvexPolygon(grid, Polygon2d(r.begin(), r.end()));
  EXPECT_EQ(countCells(spans), 70u);
  EXPECT_EQ(spans.size(), 7u);
}

TEST(Raster, AxisAlignedFootprintCountIsExact) {
  // 0.99 x 0.67 m Husky footprint at 0.04 m cells, centred between cell centres.
  GridGeometry grid{Vec2d(-5, -5), 0.04, 250, 250};
  const auto r = footprintRectangle(0.0, 0.0, 0.0, 0.99, 0.67);
  const auto spans = rasterizeConvexPolygon(grid, Polygon2d(r.begin(), r.end()));
  // Centres at ±0.02, ±0.06, …: 24 along x within ±0.495 and 16 along y within ±0.335.
  EXPECT_EQ(countCells(spans), 24u * 16u);
}

TEST(Raster, FootprintRectangleFollowsThePaperVertexEquation) {
  const double x = 1.0, y = -2.0, yaw = 0.7, l = 0.99, w = 0.67;
  const auto v = footprintRectangle(x, y, yaw, l, w);
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(yaw).toRotationMatrix();
  const int s[4][2] = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
  for (int i = 0; i < 4; ++i) {
    const Vec2d expected = Vec2d(x, y) + R * Vec2d(s[i][0] * l / 2, s[i][1] * w / 2);
    EXPECT_NEAR((v[i] - expected).norm(), 0.0, 1e-12);
  }
  EXPECT_TRUE(isConvexPolygon(v.data(), v.size()));
}

TEST(Raster, RejectsNonConvexAndNonFinitePolygons) {
  GridGeometry grid{Vec2d(0, 0), 0.1, 10, 10};
  const Polygon2d arrow = {{0, 0}, {1, 0}, {0.3, 0.3}, {0, 1}};
  EXPECT_THROW(rasterizeConvexPolygon(grid, arrow), std::invalid_argument);
  const Polygon2d star = {{0, 1}, {0.59, -0.81}, {-0.95, 0.31}, {0.95, 0.31}, {-0.59, -0.81}};
  EXPECT_FALSE(isConvexPolygon(star.data(), star.size()));
  const Polygon2d nan_poly = {{0, 0}, {1, 0}, {std::nan(""), 1}};
  EXPECT_THROW(rasterizeConvexPolygon(grid, nan_poly), std::invalid_argument);
  const Polygon2d line = {{0, 0}, {1, 1}, {2, 2}};
  EXPECT_THROW(rasterizeConvexPolygon(grid, line), std::invalid_argument);
  EXPECT_THROW(rasterizeConvexPolygon(grid, Polygon2d{{0, 0}, {1, 0}}), std::invalid_argument);
}

}  // namespace
}  // namespace me
