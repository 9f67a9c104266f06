// FreeSpaceGrid and CoverageTracker against ground truth: the free volume of an analytic hall,
// one view's ray fan against a brute-force line-of-sight count, occlusion, and the beyond-barrier
// classification of stairs_gallery.
#include "eval_worlds.h"

#include "marsupial_explorer/evaluation/coverage_tracker.h"
#include "marsupial_explorer/evaluation/free_space_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>

namespace me {
namespace {

Transform poseAt(double x, double y, double z, double yaw = 0.0) {
  Transform T = Transform::Identity();
  T.translation() = Vec3d(x, y, z);
  T.linear() = Eigen::AngleAxisd(yaw, Vec3d::UnitZ()).toRotationMatrix();
  return T;
}

struct Hall : ::testing::Test {
  World world = test::hallWithPillar();
  ReachabilityMap reach =
      Reachability(RobotModel::husky().reachabilityConfig()).compute(world, world.info().start_W);
  FreeSpaceGrid grid{world, reach, FreeSpaceGrid::Config()};
};

TEST_F(Hall, FreeVolumeMatchesTheGeometry) {
  // 10 × 6 × 3 m minus the 1 × 1 × 3 m pillar; the voxel faces fall on the walls.
  EXPECT_NEAR(grid.freeVolumeM3(), 177.0, 1e-6);
  EXPECT_EQ(grid.beyondCount(), 0u);  // the Husky reaches the whole hall
  EXPECT_TRUE(grid.isFree(grid.indexOf(Vec3d(1.0, 1.0, 1.0))));
  EXPECT_FALSE(grid.isFree(grid.indexOf(Vec3d(5.0, 0.0, 1.0))));  // pillar
  EXPECT_FALSE(grid.isFree(grid.indexOf(Vec3d(1.0, 1.0, 3.2))));  // rock above the ceiling
  EXPECT_EQ(grid.indexOf(Vec3d(1e12, 0.0, 0.0)), -1);
  EXPECT_EQ(grid.indexOf(Vec3d(std::nan(""), 0.0, 0.0)), -1);
}

TEST_F(Hall, RayFanAgreesWithBruteForceLineOfSight) {
  CoverageTracker::Config cfg;
  cfg.sensor[0].rays_vertical = 64;
  cfg.sensor[0].rays_horizontal = 1024;
  cfg.sensor[0].max_range_m = 12.0;  // the whole hall: the range shell adds no boundary effect
  CoverageTracker tracker(world, grid, cfg);
  const Transform T = poseAt(2.0, 0.5, 0.0);
  const auto fan = tracker.visibleVoxels(EvalRobot::kGround, T);
  const auto brute = tracker.visibleVoxelsBruteForce(EvalRobot::kGround, T);
  ASSERT_GT(brute.size(), 1000u);
  std::vector<std::int64_t> common;
  std::set_intersection(fan.begin(), fan.end(), brute.begin(), brute.end(),
                        std::back_inserter(common));
  // The fan sees at least 90 % of what is exactly visible; what it adds beyond that are voxels
  // whose centre is hidden or just outside the field of view but whose corner it crosses.
  EXPECT_GT(static_cast<double>(common.size()) / brute.size(), 0.90)
      << "fan " << fan.size() << " brute " << brute.size() << " common " << common.size();
  EXPECT_LT(static_cast<double>(fan.size() - common.size()) / brute.size(), 0.15)
      << "fan " << fan.size() << " brute " << brute.size() << " common " << common.size();
  // Occlusion: right behind the pillar is hidden, beside it visible.
  const auto has = [](const std::vector<std::int64_t>& v, std::int64_t i) {
    return std::binary_search(v.begin(), v.end(), i);
  };
  const std::int64_t hidden = grid.indexOf(Vec3d(6.4, 0.1, 1.0));
  const std::int64_t open = grid.indexOf(Vec3d(6.4, 2.5, 1.0));
  EXPECT_FALSE(has(brute, hidden));
  EXPECT_FALSE(has(fan, hidden));
  EXPECT_TRUE(has(brute, open));
  EXPECT_TRUE(has(fan, open));
}

TEST_F(Hall, FieldOfViewAndRangeLimitWhatIsSeen) {
  CoverageTracker::Config cfg;
  cfg.sensor[0].horizontal_fov_deg = 90.0;  // looking along +x only
  cfg.sensor[0].max_range_m = 3.0;
  CoverageTracker tracker(world, grid, cfg);
  const auto brute = tracker.visibleVoxelsBruteForce(EvalRobot::kGround, poseAt(2.0, 0.0, 0.0));
  const auto fan = tracker.visibleVoxels(EvalRobot::kGround, poseAt(2.0, 0.0, 0.0));
  const Vec3d sensor(2.0, 0.0, 0.7);
  for (const auto* set : {&brute, &fan}) {
    ASSERT_FALSE(set->empty());
    for (std::int64_t v : *set) {
      const Vec3d c = grid.center(v);
      EXPECT_LE((c - sensor).norm(), 3.0 + 0.45);  // the fan may cross a voxel's corner
      EXPECT_GT(c.x(), 2.0 - 0.3);                 // nothing behind
    }
  }
}

TEST_F(Hall, UpdateAccumulatesPerRobotAndCombined) {
  CoverageTracker::Config cfg;
  cfg.min_update_period_s = 1.0;
  CoverageTracker tracker(world, grid, cfg);
  const std::size_t first = tracker.update(EvalRobot::kGround, 10.0, poseAt(2.0, 0.0, 0.0));
  EXPECT_GT(first, 0u);
  EXPECT_EQ(tracker.update(EvalRobot::kGround, 10.5, poseAt(8.0, 0.0, 0.0)), 0u);  // too soon
  EXPECT_EQ(tracker.update(EvalRobot::kGround, 9.0, poseAt(8.0, 0.0, 0.0)), 0u);   // backwards
  EXPECT_EQ(tracker.skipped(), 1u);
  Transform bad = poseAt(2.0, 0.0, 0.0);
  bad.translation().x() = std::nan("");
  EXPECT_EQ(tracker.update(EvalRobot::kGround, 20.0, bad), 0u);
  const double g1 = tracker.exploredM3(EvalRobot::kGround);
  EXPECT_NEAR(g1, first * grid.voxelVolume(), 1e-9);
  // The same view again adds little; a view from the far side of the pillar adds more.
  tracker.update(EvalRobot::kGround, 12.0, poseAt(8.0, 0.0, 0.0));
  EXPECT_GT(tracker.exploredM3(EvalRobot::kGround), g1);
  EXPECT_LE(tracker.exploredM3(EvalRobot::kGround), grid.freeVolumeM3() + 1e-9);
  // The aerial robot at the same place as the ground robot: the union grows less than the sum.
  tracker.update(EvalRobot::kAerial, 12.0, poseAt(8.0, 0.0, 1.5));
  const double g = tracker.exploredM3(EvalRobot::kGround),
               a = tracker.exploredM3(EvalRobot::kAerial);
  EXPECT_GT(a, 0.0);
  EXPECT_GE(tracker.combinedM3(), std::max(g, a) - 1e-9);
  EXPECT_LT(tracker.combinedM3(), g + a);
  ASSERT_EQ(tracker.samples().size(), 2u);  // t = 10 and t = 12 (both robots at 12)
  EXPECT_DOUBLE_EQ(tracker.samples().back().combined_m3, tracker.combinedM3());
  EXPECT_EQ(tracker.trajectory(EvalRobot::kGround).size(), 2u);
}

TEST(StairsGalleryGrid, BeyondTheBarrierIsWhatOnlyAFlyerReaches) {
  const auto& sg = test::StairsGallery::get();
  const FreeSpaceGrid grid(sg.world, sg.reach, FreeSpaceGrid::Config());
  auto beyond = [&](double x, double y, double z) {
    return grid.isBeyondBarrier(grid.indexOf(Vec3d(x, y, z)));
  };
  EXPECT_FALSE(beyond(4.0, 0.0, 1.0));    // start area
  EXPECT_FALSE(beyond(26.0, 0.0, 1.0));   // tunnel under the gallery
  EXPECT_FALSE(beyond(12.0, 7.0, 1.0));   // before the pit
  EXPECT_TRUE(beyond(26.0, 0.0, 4.0));    // the gallery over the tunnel
  EXPECT_TRUE(beyond(48.0, 0.0, 4.0));    // gallery end
  EXPECT_TRUE(beyond(32.0, 0.0, 3.0));    // over the stairs
  EXPECT_TRUE(beyond(12.0, 10.0, -1.0));  // in the pit
  EXPECT_TRUE(beyond(12.0, 20.0, 1.0));   // beyond the pit
  EXPECT_TRUE(beyond(20.0, 4.0, 11.0));   // the loft
  EXPECT_GT(grid.beyondVolumeM3(), 300.0);
  EXPECT_LT(grid.beyondVolumeM3(), grid.freeVolumeM3());
  // The gallery and the pit branch are different regions.
  const int gallery = grid.region(grid.indexOf(Vec3d(48.0, 0.0, 4.0)));
  const int branch = grid.region(grid.indexOf(Vec3d(12.0, 20.0, 1.0)));
  EXPECT_GE(gallery, 0);
  EXPECT_GE(branch, 0);
  EXPECT_NE(gallery, branch);
}

TEST(CoverageConfig, BadValuesAreRefused) {
  const World world = test::hallWithPillar();
  const ReachabilityMap reach =
      Reachability(RobotModel::husky().reachabilityConfig()).compute(world, world.info().start_W);
  FreeSpaceGrid::Config gc;
  gc.voxel_size_m = 0.0;
  EXPECT_THROW(FreeSpaceGrid(world, reach, gc), std::exception);
  const FreeSpaceGrid grid(world, reach, FreeSpaceGrid::Config());
  CoverageTracker::Config cc;
  cc.sensor[1].rays_vertical = 0;
  EXPECT_THROW(CoverageTracker(world, grid, cc), std::exception);
  cc = CoverageTracker::Config();
  cc.sensor[0].max_range_m = -1.0;
  EXPECT_THROW(CoverageTracker(world, grid, cc), std::exception);
}

}  // namespace
}  // namespace me
