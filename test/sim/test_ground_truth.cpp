// GroundTruth and Reachability: analytic ramps and steps, multi-level columns, the shipped
// worlds' checkpoints (stairs, pit, every branch).
#include "marsupial_explorer/sim/ground_truth.h"
#include "marsupial_explorer/sim/reachability.h"
#include "marsupial_explorer/sim/robot_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace me {
namespace {

constexpr double kDeg = M_PI / 180.0;

World loadShipped(const std::string& name) {
  return World::fromYamlFile(std::string(ME_SOURCE_DIR) + "/config/worlds/" + name + ".yaml");
}

class RampSlope : public ::testing::TestWithParam<double> {};

TEST_P(RampSlope, ReportsTheTrueSlope) {
  const double slope_deg = GetParam();
  const World w = World::fromYamlString(
      "name: ramp\nstart: {position: [0, 0, 0]}\n"
      "chambers: [{min: [-5, -5, 0], max: [15, 5, 8]}]\n"
      "ramps: [{start: [1, 0, 0], yaw_deg: 30, slope_deg: " +
      std::to_string(slope_deg) + ", length_m: 6, width_m: 3, material: gravel}]\n");
  const GroundTruth gt(w);
  const Vec2d mid = Vec2d(1, 0) + 3.0 * Vec2d(std::cos(30 * kDeg), std::sin(30 * kDeg));
  const auto slope = gt.slopeRad(mid.x(), mid.y(), 1.0);
  ASSERT_TRUE(slope);
  EXPECT_NEAR(*slope / kDeg, slope_deg, 0.1);
  EXPECT_NEAR(*gt.groundHeight(mid.x(), mid.y(), 1.0), 3.0 * std::tan(slope_deg * kDeg), 1e-9);
  EXPECT_EQ(*gt.terrainClass(mid.x(), mid.y(), 1.0), TerrainClass::kRough);
  EXPECT_LT(*gt.roughnessM(mid.x(), mid.y(), 1.0), 1e-6);  // a plane
  EXPECT_NEAR(*gt.slopeRad(-3.0, 0.0, 0.0), 0.0, 1e-12);   // the flat floor
}

INSTANTIATE_TEST_SUITE_P(Slopes, RampSlope, ::testing::Values(5.0, 20.0, 35.0));

TEST(GroundTruth, StepOf15cm) {
  const World w = World::fromYamlString(R"(
name: step
start: {position: [0, 0, 0]}
chambers: [{min: [-5, -5, 0], max: [5, 5, 4]}]
rubble: [{shape: box, center: [2, 0, 0.075], size: [2, 4, 0.15], material: concrete}]
)");
  const GroundTruth gt(w);
  EXPECT_NEAR(*gt.stepHeightM(1.0, 0.0, 0.0), 0.15, 1e-9);  // the edge at x = 1
  EXPECT_NEAR(*gt.stepHeightM(1.0, 0.0, 0.15), 0.15, 1e-9);
  EXPECT_NEAR(*gt.stepHeightM(-2.0, 0.0, 0.0), 0.0, 1e-12);
  EXPECT_NEAR(*gt.groundHeight(2.0, 0.0, 0.0), 0.15, 1e-9);
  EXPECT_GT(*gt.roughnessM(1.0, 0.0, 0.0), 0.03);
  // The robot (max step 0.10 m) cannot climb it.
  const Reachability r(RobotModel::husky().reachabilityConfig());
  const ReachabilityMap m = r.compute(w, Vec3d(-3, 0, 0));
  ASSERT_TRUE(m.start_valid);
  EXPECT_TRUE(m.isReachable(Vec3d(-1.0, 0.0, 0.0)));
  EXPECT_FALSE(m.isReachable(Vec3d(2.0, 0.0, 0.15)));
}

TEST(GroundTruth, MultiLevelColumnsOfStairsGallery) {
  const World w = loadShipped("stairs_gallery");
  const GroundTruth gt(w);
  const auto levels = gt.levels(26.0, 0.0);  // tunnel floor under the gallery
  ASSERT_EQ(levels.size(), 2u);
  EXPECT_NEAR(levels[0].z_m, 0.0, 1e-9);
  EXPECT_NEAR(levels[1].z_m, 3.0, 1e-9);
  EXPECT_NEAR(*gt.groundHeight(26.0, 0.0, 0.2), 0.0, 1e-9);
  EXPECT_NEAR(*gt.groundHeight(26.0, 0.0, 2.8), 3.0, 1e-9);
  EXPECT_EQ(*gt.terrainClass(27.0, 0.0, 0.0), TerrainClass::kRough);  // gravel patch
  // Step i of the stairs (rise 0.2, run 0.27 from x = 30).
  EXPECT_NEAR(*gt.groundHeight(30.0 + 0.27 * 4.5, 0.0, 1.0), 1.0, 1e-9);
  EXPECT_NEAR(*gt.stepHeightM(30.0 + 0.27 * 4.0, 0.0, 1.0), 0.2, 1e-9);
  EXPECT_NEAR(*gt.groundHeight(12.0, 10.0, -1.0), -2.0, 1e-9);  // pit bottom
  EXPECT_GT(*gt.stepHeightM(12.0, 8.75, 0.0), 1.9);             // pit edge
}

void expectCheckpoints(const std::string& name) {
  const World w = loadShipped(name);
  const Reachability r(RobotModel::husky().reachabilityConfig());
  const ReachabilityMap m = r.compute(w, w.info().start_W);
  ASSERT_TRUE(m.start_valid) << name;
  for (const Checkpoint& c : w.info().checkpoints) {
    EXPECT_EQ(m.isReachable(c.position_W, 0.3), c.ground_reachable)
        << name << ": checkpoint " << c.name;
  }
}

TEST(Reachability, StopsAtTheStairsAndThePitOfStairsGallery) {
  expectCheckpoints("stairs_gallery");
  const World w = loadShipped("stairs_gallery");
  const ReachabilityMap m =
      Reachability(RobotModel::husky().reachabilityConfig()).compute(w, w.info().start_W);
  // The deployment boundary lies at the stair foot and at the pit's near edge.
  bool at_stairs = false, at_pit = false;
  for (const Vec3d& p : m.deployment_boundary_W) {
    at_stairs |= p.x() > 28.0 && p.x() < 30.0 && std::abs(p.y()) < 2.0;
    at_pit |= std::abs(p.x() - 12.0) < 1.8 && p.y() > 7.5 && p.y() < 8.75;
  }
  EXPECT_TRUE(at_stairs);
  EXPECT_TRUE(at_pit);
}

TEST(Reachability, CoversEveryBranchOfTunnelJunction) { expectCheckpoints("tunnel_junction"); }

// The short-mission rostest's world: the only deployment boundary is the stairs' foot.
TEST(Reachability, StopsAtTheStairsOfStairsShort) {
  expectCheckpoints("stairs_short");
  const World w = loadShipped("stairs_short");
  const ReachabilityMap m =
      Reachability(RobotModel::husky().reachabilityConfig()).compute(w, w.info().start_W);
  ASSERT_FALSE(m.deployment_boundary_W.empty());
  for (const Vec3d& p : m.deployment_boundary_W) {
    EXPECT_GT(p.x(), 10.0) << p.transpose();
    EXPECT_LT(p.x(), 12.0) << p.transpose();
  }
}

TEST(Reachability, RespectsTheSlopeLimitInMixedTerrain) { expectCheckpoints("mixed_terrain"); }

TEST(Reachability, UndrivableStartIsReported) {
  const World w = loadShipped("stairs_gallery");
  const ReachabilityMap m =
      Reachability(RobotModel::husky().reachabilityConfig()).compute(w, Vec3d(32.0, 0.0, 1.6));
  EXPECT_FALSE(m.start_valid);
  EXPECT_EQ(m.count(ReachabilityMap::State::kReachable), 0u);
}

// The footprint disc (0.385 m: the Husky's half width + 5 cm) must stand on continuous floor; a
// wall or a step just outside it does not touch the robot. On the grid's row y = 0.05 a wall's face
// at y = 0.44 and a 0.2 m step's face at y = -0.34 lie 0.39 m from the disc's centre: the 0.78 m
// passage between them is drivable (it was not while a step from a cell under the disc to a cell
// outside it counted: that ring kept walls and steps 0.1 m further away).
TEST(Reachability, AWallOrAStepBesideTheFootprintDoesNotBlockIt) {
  const World w = World::fromYamlString(R"(
name: passage
start: {position: [-4, 0.05, 0]}
chambers: [{min: [-5, -3, 0], max: [5, 3, 3]}]
rubble:
  - {shape: box, center: [2, 1.72, 1.5], size: [4, 2.56, 3], material: concrete}
  - {shape: box, center: [2, -1.67, 0.1], size: [4, 2.66, 0.2], material: concrete}
)");
  const Reachability r(RobotModel::husky().reachabilityConfig());
  const ReachabilityMap m = r.compute(w, w.info().start_W);
  ASSERT_TRUE(m.start_valid);
  EXPECT_TRUE(m.isReachable(Vec3d(2.05, 0.05, 0.0)));    // 0.39 m from the wall and the step
  EXPECT_TRUE(m.isReachable(Vec3d(4.55, 0.05, 0.0)));    // through the passage
  EXPECT_FALSE(m.isReachable(Vec3d(2.05, 0.15, 0.0)));   // the disc would touch the wall
  EXPECT_FALSE(m.isReachable(Vec3d(2.05, -0.05, 0.0)));  // and straddle the step
  EXPECT_FALSE(m.isReachable(Vec3d(2.05, -1.5, 0.2)));   // the step's top: reached only over it
}
}  // namespace
}  // namespace me
