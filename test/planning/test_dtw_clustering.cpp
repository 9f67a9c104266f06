// DTW against hand-computed cases; clustering splits junction branches, merges near-duplicates.
#include "marsupial_explorer/planning/dtw.h"
#include "marsupial_explorer/planning/path_clustering.h"

#include <gtest/gtest.h>

#include <cmath>

namespace me {
namespace {

Path3d line(const Vec3d& a, const Vec3d& b, int n) {
  Path3d p;
  for (int i = 0; i < n; ++i) p.push_back(a + (b - a) * (double(i) / (n - 1)));
  return p;
}

TEST(Dtw, IdenticalPathsAreZero) {
  const Path3d p = line(Vec3d(0, 0, 0), Vec3d(5, 1, 0), 11);
  const auto r = dtw(p, p);
  EXPECT_DOUBLE_EQ(r.total_m, 0.0);
  EXPECT_EQ(r.steps, 11u);
}

TEST(Dtw, ShiftedCopyCostsTheShiftPerStep) {
  const Path3d a = line(Vec3d(0, 0, 0), Vec3d(4, 0, 0), 5);
  Path3d b = a;
  for (auto& q : b) q.y() += 0.5;
  const auto r = dtw(a, b);
  EXPECT_NEAR(r.total_m, 5 * 0.5, 1e-12);
  EXPECT_NEAR(r.mean_m(), 0.5, 1e-12);
}

TEST(Dtw, UnequalLengthsHandComputed) {
  // a = (0), (1), (2) ; b = (0), (2) on the x axis.
  // Optimal warping: (a0,b0)=0, (a1,b0)=1 or (a1,b1)=1, (a2,b1)=0 → total 1, 3 steps.
  const Path3d a = {Vec3d(0, 0, 0), Vec3d(1, 0, 0), Vec3d(2, 0, 0)};
  const Path3d b = {Vec3d(0, 0, 0), Vec3d(2, 0, 0)};
  const auto r = dtw(a, b);
  EXPECT_DOUBLE_EQ(r.total_m, 1.0);
  EXPECT_EQ(r.steps, 3u);
  EXPECT_DOUBLE_EQ(dtw(b, a).total_m, 1.0);
  // One point against three: every point matched to it: 1 + 0 + 1 (centre (1,0,0)).
  const Path3d c = {Vec3d(1, 0, 0)};
  EXPECT_DOUBLE_EQ(dtw(a, c).total_m, 2.0);
  EXPECT_TRUE(std::isinf(dtw(a, Path3d{}).total_m));
  EXPECT_DOUBLE_EQ(dtw(Path3d{}, Path3d{}).total_m, 0.0);
}

TEST(Dtw, ResampleKeepsEndsAndSpacing) {
  const Path3d p = {Vec3d(0, 0, 0), Vec3d(1, 0, 0), Vec3d(1, 2.2, 0)};
  const Path3d r = resamplePath(p, 0.5);
  EXPECT_TRUE(r.front().isApprox(p.front()));
  EXPECT_TRUE(r.back().isApprox(p.back()));
  ASSERT_EQ(r.size(), 8u);  // 0, .5, 1, (1,.5), (1,1), (1,1.5), (1,2), end (1,2.2)
  EXPECT_TRUE(r[3].isApprox(Vec3d(1, 0.5, 0)));
  EXPECT_THROW(resamplePath(p, 0.0), std::invalid_argument);
}

TEST(PathClustering, SplitsJunctionBranchesAndMergesNearDuplicates) {
  // A junction at (5, 0): branch L goes to (10, 5), branch R to (10, -5). Two near-duplicates
  // per branch (0.2 m apart) and a straight one.
  const Vec3d o(0, 0, 0), j(5, 0, 0);
  auto via = [&](const Vec3d& end, double dy) {
    Path3d p = line(o, j, 6);
    const Path3d tail = line(j, end + Vec3d(0, dy, 0), 8);
    p.insert(p.end(), tail.begin() + 1, tail.end());
    return p;
  };
  const std::vector<Path3d> paths = {via(Vec3d(10, 5, 0), 0.0), via(Vec3d(10, 5, 0), 0.2),
                                     via(Vec3d(10, -5, 0), 0.0), via(Vec3d(10, -5, 0), -0.2),
                                     line(o, Vec3d(12, 0, 0), 13)};
  const std::vector<double> scores = {0.5, 0.9, 0.7, 0.6, 0.4};
  PathClusteringConfig config;
  config.dtw_threshold_m = 1.0;
  const auto clusters = clusterPaths(paths, scores, config);
  ASSERT_EQ(clusters.size(), 3u);
  // Highest score first: path 1 represents branch L, 2 branch R, 4 the straight one.
  EXPECT_EQ(clusters[0].representative, 1u);
  EXPECT_EQ(clusters[0].members, (std::vector<std::size_t>{1, 0}));
  EXPECT_EQ(clusters[1].representative, 2u);
  EXPECT_EQ(clusters[1].members, (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(clusters[2].members, (std::vector<std::size_t>{4}));
  config.dtw_threshold_m = 100.0;
  EXPECT_EQ(clusterPaths(paths, scores, config).size(), 1u);
  EXPECT_THROW(clusterPaths(paths, {1.0}, config), std::invalid_argument);
}

}  // namespace
}  // namespace me
