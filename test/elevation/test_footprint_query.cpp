// FootprintQuery against a brute-force point-in-polygon average over every cell of the map, for
// random poses, on a moved (wrapped) ElevationMap and on a linear TraversabilityGrid.
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/elevation/footprint_query.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace me {
namespace {

struct Brute {
  double avg = NAN, min = NAN, unknown_fraction = 1.0;
  std::uint32_t cells = 0;
  bool ambiguous = false;  // a cell centre within 1e-9 m of the boundary
};

double distanceToSegment(const Vec2d& p, const Vec2d& a, const Vec2d& b) {
  const Vec2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

Brute bruteForce(const ElevationMap& map, const Pose2d& pose, double l, double w) {
  const auto poly = footprintRectangle(pose.x, pose.y, pose.yaw, l, w);
  const GridGeometry g = map.geometry();
  Brute b;
  double sum = 0.0, mn = INFINITY;
  std::uint32_t known = 0;
  for (int iy = 0; iy < g.size_y; ++iy) {
    for (int ix = 0; ix < g.size_x; ++ix) {
      const Vec2d c = g.cellCenter(ix, iy);
      for (std::size_t i = 0; i < 4; ++i) {
        if (distanceToSegment(c, poly[i], poly[(i + 1) % 4]) < 1e-9) b.ambiguous = true;
      }
      if (!pointInConvexPolygon(c, poly.data(), poly.size())) continue;
      ++b.cells;
      const float t =
          map.at(ElevationMap::kTraversability, map.originCellX() + ix, map.originCellY() + iy);
      if (std::isnan(t)) continue;
      sum += t;
      mn = std::min(mn, double(t));
      ++known;
    }
  }
  if (b.cells) b.unknown_fraction = double(b.cells - known) / b.cells;
  if (known) {
    b.avg = sum / known;
    b.min = mn;
  }
  return b;
}

ElevationMap randomMap(std::uint32_t seed) {
  ElevationMap::Config c;
  c.resolution_m = 0.04;
  c.length_x_m = 4.0;
  c.length_y_m = 3.2;
  ElevationMap map(c);
  map.moveTo(Vec2d(1.37, -0.81));  // wraps the storage
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  float* t = map.layerData(ElevationMap::kTraversability);
  for (int i = 0; i < map.sizeX() * map.sizeY(); ++i) t[i] = u(rng) < 0.1f ? kUnknownF : u(rng);
  return map;
}

void expectEqual(const FootprintStats& s, const Brute& b) {
  EXPECT_EQ(s.cell_count, b.cells);
  EXPECT_NEAR(s.unknown_fraction, b.unknown_fraction, 1e-6);
  ASSERT_EQ(std::isnan(s.trav_avg), std::isnan(b.avg));
  if (!std::isnan(b.avg)) {
    EXPECT_NEAR(s.trav_avg, b.avg, 1e-6);
    EXPECT_NEAR(s.trav_min, b.min, 1e-6);
  }
}

TEST(FootprintQuery, EqualsBruteForceForRandomPoses) {
  const ElevationMap map = randomMap(1);
  FootprintQuery q(FootprintQuery::Config{});
  const GridGeometry g = map.geometry();
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> ux(g.origin_m.x() - 0.5,
                                            g.origin_m.x() + g.size_x * g.resolution_m + 0.5);
  std::uniform_real_distribution<double> uy(g.origin_m.y() - 0.5,
                                            g.origin_m.y() + g.size_y * g.resolution_m + 0.5);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI), size(0.1, 1.5);
  int compared = 0;
  for (int i = 0; i < 200; ++i) {
    const Pose2d pose{ux(rng), uy(rng), yaw(rng)};
    const bool configured = i % 2 == 0;
    const double l = configured ? 0.99 : size(rng), w = configured ? 0.67 : size(rng);
    const Brute b = bruteForce(map, pose, l, w);
    if (b.ambiguous) continue;
    ++compared;
    expectEqual(configured ? q.query(map.view(ElevationMap::kTraversability), pose)
                           : q.query(map.view(ElevationMap::kTraversability), pose, l, w),
                b);
  }
  EXPECT_GT(compared, 190);
}

TEST(FootprintQuery, BatchAndLinearGridGiveTheSameAnswers) {
  const ElevationMap map = randomMap(3);
  TraversabilityGrid grid;
  map.toGrid(&grid);
  FootprintQuery q(FootprintQuery::Config{});
  std::vector<Pose2d> poses;
  for (int i = 0; i < 50; ++i) poses.push_back({1.37 + 0.03 * i - 0.7, -0.81 + 0.01 * i, 0.1 * i});
  const auto batch = q.queryBatch(map.view(ElevationMap::kTraversability), poses);
  const auto linear = q.queryBatch(viewOf(grid, grid.traversability), poses);
  ASSERT_EQ(batch.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(batch[i].cell_count, linear[i].cell_count);
    EXPECT_EQ(batch[i].trav_avg, linear[i].trav_avg);
    EXPECT_EQ(batch[i].trav_min, linear[i].trav_min);
    EXPECT_GT(batch[i].cell_count, 300u);  // 0.99 x 0.67 m at 0.04 m: about 414 cells
  }
}

TEST(FootprintQuery, OutsideOrInvalidPosesAreUnknown) {
  const ElevationMap map = randomMap(4);
  FootprintQuery q(FootprintQuery::Config{});
  const auto far = q.query(map.view(ElevationMap::kTraversability), {100.0, 100.0, 0.0});
  EXPECT_EQ(far.cell_count, 0u);
  EXPECT_TRUE(std::isnan(far.trav_avg));
  EXPECT_EQ(far.unknown_fraction, 1.0f);
  const auto bad = q.query(map.view(ElevationMap::kTraversability), {NAN, 0.0, 0.0});
  EXPECT_EQ(bad.cell_count, 0u);
  EXPECT_THROW(FootprintQuery(FootprintQuery::Config{0.0, 0.5}), ConfigError);
}

}  // namespace
}  // namespace me
