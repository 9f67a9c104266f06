// ScanColocalizer on the real Luminar recording (../shared/data/real): a scan against itself moved
// by random known transforms (any yaw, up to 5 m) plus 2 cm noise; non-overlapping scans refused.
#include "luminar_scans.h"
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/handoff/scan_colocalizer.h"

#include <gtest/gtest.h>

namespace me {
namespace {

class ColocalizerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scans_ = new std::vector<std::vector<Vec3f>>(
        test::luminarScans(std::string(ME_SHARED_DATA_DIR) + "/luminar_highway_lidar.bag"));
  }
  static void TearDownTestSuite() { delete scans_; }
  static std::vector<std::vector<Vec3f>>* scans_;
};
std::vector<std::vector<Vec3f>>* ColocalizerTest::scans_ = nullptr;

// The bound: error < 0.1 m and < 1° in ≥ 95 % of 20 random cases.
TEST_F(ColocalizerTest, RecoversKnownTransformsOfARealScan) {
  ASSERT_EQ(scans_->size(), 5u);
  const ScanColocalizer colocalizer(ScanColocalizerConfig{});
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI), t(-5.0, 5.0);
  constexpr int kCases = 20;
  int good = 0, wrong_but_accepted = 0;
  double worst_time = 0.0;
  for (int i = 0; i < kCases; ++i) {
    const auto& source = (*scans_)[i % scans_->size()];
    // The "aerial" scan: the same scene seen from a pose T_source_target away, with noise.
    const Transform T_target_source =
        makeTransformXyzYaw(t(rng), t(rng), 0.3 * t(rng) / 5.0, yaw(rng));
    const auto target = test::movedCopy(source, T_target_source, 0.02f, &rng);
    const auto r = colocalizer.align(source, target);
    worst_time = std::max(worst_time, r.time_s);
    const double dt = (r.T_target_source.translation() - T_target_source.translation()).norm();
    const double dr = rotationDistance(r.T_target_source, T_target_source);
    const bool close = dt < 0.1 && dr < M_PI / 180.0;
    good += r.success && close;
    wrong_but_accepted += r.success && !close;
    if (!(r.success && close)) {
      ADD_FAILURE() << "case " << i << ": " << r.message << " dt " << dt << " dr " << dr;
    }
  }
  EXPECT_GE(good, 19) << "of " << kCases;
  RecordProperty("good", good);
  RecordProperty("worst_time_s", std::to_string(worst_time));
}

// The scan's near part (y < 25 m in the sensor frame) against its far part (y ≥ 30 m): both
// hold thousands of points and the same kind of road, but no common surface.
TEST_F(ColocalizerTest, RefusesScansThatDoNotOverlap) {
  const ScanColocalizer colocalizer(ScanColocalizerConfig{});
  for (std::size_t i = 0; i < 2; ++i) {
    std::vector<Vec3f> near, far;
    for (const auto& p : (*scans_)[i]) {
      if (!p.allFinite()) continue;
      if (p.y() < 25.0f) near.push_back(p);
      if (p.y() >= 30.0f) far.push_back(p);
    }
    ASSERT_GT(near.size(), 5000u);
    ASSERT_GT(far.size(), 5000u);
    const auto r = colocalizer.align(near, far);
    EXPECT_FALSE(r.success) << r.message;
    EXPECT_NE(r.message.find("refused"), std::string::npos);
    EXPECT_EQ(r.message.find("too few points"), std::string::npos) << r.message;
  }
}

TEST_F(ColocalizerTest, RefinesFromAnInitialGuess) {
  const auto& source = (*scans_)[1];
  std::mt19937 rng(5);
  const Transform T_target_source = makeTransformXyzYaw(-2.0, 3.5, 0.1, -2.2);
  const auto target = test::movedCopy(source, T_target_source, 0.02f, &rng);
  const ScanColocalizer colocalizer(ScanColocalizerConfig{});
  const Transform guess = T_target_source * makeTransformXyzYaw(0.3, -0.2, 0.0, 0.04);
  const auto r = colocalizer.align(source, target, guess);
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_LT((r.T_target_source.translation() - T_target_source.translation()).norm(), 0.1);
  EXPECT_LT(rotationDistance(r.T_target_source, T_target_source), M_PI / 180.0);
  EXPECT_EQ(r.matches, 0u);  // the feature stage was skipped
  // A guess half a turn off leaves GICP in a wrong minimum: refused, not returned.
  const auto wrong =
      colocalizer.align(source, target, T_target_source * makeTransformXyzYaw(0, 0, 0, M_PI));
  EXPECT_FALSE(wrong.success) << wrong.message;
}

TEST(Colocalizer, RefusesTooFewPointsAndCountsNonFinite) {
  const ScanColocalizer colocalizer(ScanColocalizerConfig{});
  std::vector<Vec3f> few = {Vec3f(1, 2, 3), Vec3f(std::nanf(""), 0, 0)};
  const auto r = colocalizer.align(few, few);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.dropped_points, 2u);
  EXPECT_NE(r.message.find("too few points"), std::string::npos);
  ScanColocalizerConfig bad;
  bad.voxel_size_m = -1.0;
  EXPECT_THROW(ScanColocalizer{bad}, ConfigError);
  bad = ScanColocalizerConfig{};
  bad.feature_voxel_size_m = 1e-9;  // would keep every point: refused below kMinVoxelSizeM
  EXPECT_THROW(ScanColocalizer{bad}, ConfigError);
  bad = ScanColocalizerConfig{};
  bad.feature_radius_m = bad.normal_radius_m;
  EXPECT_THROW(ScanColocalizer{bad}, ConfigError);
  bad = ScanColocalizerConfig{};
  bad.ransac.confidence = 1.5;
  EXPECT_THROW(ScanColocalizer{bad}, ConfigError);
}

}  // namespace
}  // namespace me
