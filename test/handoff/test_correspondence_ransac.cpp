// Correspondence RANSAC on synthetic matches: a known rigid motion with 80 % wrong matches and
// noise is recovered; a set of pure outliers is no consistent match.
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/handoff/correspondence_ransac.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace me {
namespace {

struct Matches {
  std::vector<Vec3f> source, target;
};

Matches makeMatches(const Transform& T, int inliers, int outliers, std::mt19937* rng) {
  std::uniform_real_distribution<float> u(-30.0f, 30.0f);
  std::normal_distribution<float> noise(0.0f, 0.1f);
  Matches m;
  for (int i = 0; i < inliers + outliers; ++i) {
    const Vec3f s(u(*rng), u(*rng), 0.2f * u(*rng));
    m.source.push_back(s);
    if (i < inliers) {
      m.target.push_back((T * s.cast<double>()).cast<float>() +
                         Vec3f(noise(*rng), noise(*rng), noise(*rng)));
    } else {
      m.target.emplace_back(u(*rng), u(*rng), 0.2f * u(*rng));
    }
  }
  return m;
}

TEST(CorrespondenceRansac, RecoversAMotionFromMostlyWrongMatches) {
  std::mt19937 rng(3);
  const Transform T = makeTransformXyzYaw(4.0, -3.0, 0.4, 2.8);
  const Matches m = makeMatches(T, 60, 240, &rng);
  const RansacResult r = estimateRigidRansac(m.source, m.target, CorrespondenceRansacConfig{});
  ASSERT_TRUE(r.found);
  EXPECT_LT((r.T_target_source.translation() - T.translation()).norm(), 0.1);
  EXPECT_LT(rotationDistance(r.T_target_source, T), 0.01);
  EXPECT_GE(r.inliers.size(), 55u);
  EXPECT_LE(r.inliers.size(), 70u);  // a few outliers may fall within 1.5 m by chance
  EXPECT_LT(r.iterations, CorrespondenceRansacConfig{}.max_iterations);  // stopped adaptively
}

TEST(CorrespondenceRansac, FindsNothingInPureOutliers) {
  std::mt19937 rng(4);
  const Matches m = makeMatches(Transform::Identity(), 0, 300, &rng);
  CorrespondenceRansacConfig c;
  c.min_inliers = 12;
  c.max_iterations = 5000;
  const RansacResult r = estimateRigidRansac(m.source, m.target, c);
  EXPECT_FALSE(r.found);
  EXPECT_TRUE(r.inliers.empty());
}

TEST(CorrespondenceRansac, RejectsBadInputAndConfig) {
  CorrespondenceRansacConfig c;
  EXPECT_THROW(estimateRigidRansac({Vec3f::Zero()}, {}, c), std::invalid_argument);
  EXPECT_FALSE(estimateRigidRansac({}, {}, c).found);
  c.edge_similarity = 1.5;
  EXPECT_THROW(c.validate(), ConfigError);
  c = CorrespondenceRansacConfig{};
  c.min_inliers = 2;
  EXPECT_THROW(c.validate(), ConfigError);
  EXPECT_THROW(fitRigid({Vec3f::Zero()}, {Vec3f::Zero()}, {0}), std::invalid_argument);
}

}  // namespace
}  // namespace me
