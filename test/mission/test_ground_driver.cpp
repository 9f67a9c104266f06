// GroundDriver and TraversalCheck against the ground truth of the shipped stairs_gallery world
// (it stops at the foot of the stairs and at the pit edge, and says why) and of synthetic
// corridors (it drives them within its speed and acceleration limits).
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/mission/ground_driver.h"
#include "marsupial_explorer/mission/path_tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

namespace me {
namespace {

constexpr double kDt = 0.02;  // 50 Hz, the node's physics step

World loadShipped(const std::string& name) {
  return World::fromYamlFile(std::string(ME_SOURCE_DIR) + "/config/worlds/" + name + ".yaml");
}

/// stairs_gallery and its reachability, computed once for the whole suite.
class StairsGallery : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    world_ = std::make_unique<World>(loadShipped("stairs_gallery"));
    check_ = std::make_unique<TraversalCheck>(*world_, RobotModel::husky(), world_->info().start_W);
  }
  static void TearDownTestSuite() {
    check_.reset();
    world_.reset();
  }
  /// Drives until arrived or t_max; records the limits seen.
  struct Run {
    double max_v = 0, max_w = 0, max_dv = 0;
  };
  static Run drive(GroundDriver* d, double t_max_s) {
    Run r;
    double v_prev = d->linearSpeed();
    for (double t = 0; t < t_max_s && d->state() != DriveState::kArrived; t += kDt) {
      d->step(kDt);
      r.max_v = std::max(r.max_v, std::abs(d->linearSpeed()));
      r.max_w = std::max(r.max_w, std::abs(d->angularSpeed()));
      if (!d->stuck() && !d->fallen())
        r.max_dv = std::max(r.max_dv, std::abs(d->linearSpeed() - v_prev));
      v_prev = d->linearSpeed();
    }
    return r;
  }
  static std::unique_ptr<World> world_;
  static std::unique_ptr<TraversalCheck> check_;
};
std::unique_ptr<World> StairsGallery::world_;
std::unique_ptr<TraversalCheck> StairsGallery::check_;

TEST_F(StairsGallery, CheckpointsAgreeWithTheWorldFile) {
  for (const Checkpoint& c : world_->info().checkpoints) {
    std::string why;
    const bool ok = check_->allowed(c.position_W.x(), c.position_W.y(), c.position_W.z(), &why);
    EXPECT_EQ(ok, c.ground_reachable) << c.name << ": " << why;
    if (!ok) {
      EXPECT_FALSE(why.empty()) << c.name;
    }
  }
}

TEST_F(StairsGallery, StopsAtTheFootOfTheStairs) {
  const World::Info& info = world_->info();
  GroundDriver d(*check_, GroundDriverConfig(), info.start_W, info.start_yaw_rad);
  d.setPath({Vec3d(2, 0, 0), Vec3d(12, 0, 0), Vec3d(33, 0, 0), Vec3d(40, 0, 3)});
  drive(&d, 90.0);
  EXPECT_NE(d.state(), DriveState::kArrived);
  EXPECT_TRUE(d.stuck());
  EXPECT_FALSE(d.fallen());
  EXPECT_EQ(d.fallEvents(), 0u);
  EXPECT_GE(d.stuckEvents(), 1u);
  const Vec3d p = d.pose().translation();
  EXPECT_GT(p.x(), 28.5) << d.stuckReason();  // it drove the whole tunnel
  EXPECT_LT(p.x(), 30.0);                     // and never climbed the first step (x = 30)
  EXPECT_NEAR(p.z(), 0.0, 0.05);
  EXPECT_NE(d.stuckReason().find("step up of 0.20 m > 0.10 m"), std::string::npos)
      << d.stuckReason();
  // Still stuck, it does not move however long the planner insists.
  const double x = p.x();
  drive(&d, 10.0);
  EXPECT_NEAR(d.pose().translation().x(), x, 1e-9);
  EXPECT_EQ(d.stuckEvents(), 1u);
  EXPECT_GT(d.refusedSteps(), 100u);
}

// Driven over the pit's rim: a fall (a real robot would go over the edge), not a stuck event; the
// simulator holds the robot at the rim. The stairs' 0.2 m step up is no fall (above).
TEST_F(StairsGallery, DrivingOverThePitsRimIsAFall) {
  const World::Info& info = world_->info();
  GroundDriver d(*check_, GroundDriverConfig(), info.start_W, info.start_yaw_rad);
  d.setPath({Vec3d(2, 0, 0), Vec3d(12, 0, 0), Vec3d(12, 14, 0)});
  drive(&d, 60.0);
  EXPECT_TRUE(d.fallen());
  EXPECT_FALSE(d.stuck());
  EXPECT_EQ(d.fallEvents(), 1u);
  EXPECT_EQ(d.stuckEvents(), 0u);
  const Vec3d p = d.pose().translation();
  EXPECT_NEAR(p.x(), 12.0, 0.3);
  EXPECT_GT(p.y(), 7.5) << d.fallReason();
  EXPECT_LT(p.y(), 8.75);  // the pit begins at y = 8.75
  EXPECT_NEAR(p.z(), 0.0, 0.05);
  EXPECT_NE(d.fallReason().find("over a drop of 2.00 m"), std::string::npos) << d.fallReason();
  // A new goal back towards the junction frees it.
  d.setGoal(Vec3d(12, 2, 0));
  drive(&d, 30.0);
  EXPECT_EQ(d.state(), DriveState::kArrived);
  EXPECT_FALSE(d.fallen());
  EXPECT_EQ(d.fallEvents(), 1u);
  EXPECT_EQ(d.stuckEvents(), 0u);
}

TEST(GroundDriver, DrivesAClearCorridorWithinItsLimits) {
  const World w = World::fromYamlString(
      "name: corridor\nstart: {position: [1, 0, 0]}\n"
      "tunnels: [{name: t, points: [[0, 0, 0], [12, 0, 0], [12, 12, 0]], width_m: 3.0, "
      "height_m: 2.5}]\n");
  const TraversalCheck check(w, RobotModel::husky(), w.info().start_W);
  GroundDriverConfig c;
  c.max_linear_mps = 0.8;
  GroundDriver d(check, c, w.info().start_W, 0.0);
  d.setPath({Vec3d(1, 0, 0), Vec3d(12, 0, 0), Vec3d(12, 11, 0)});
  double max_v = 0, max_w = 0, max_dv = 0, max_dw = 0, v_prev = 0, w_prev = 0;
  for (int i = 0; i < 3000 && d.state() != DriveState::kArrived; ++i) {
    d.step(kDt);
    max_v = std::max(max_v, d.linearSpeed());
    max_w = std::max(max_w, std::abs(d.angularSpeed()));
    max_dv = std::max(max_dv, std::abs(d.linearSpeed() - v_prev));
    max_dw = std::max(max_dw, std::abs(d.angularSpeed() - w_prev));
    v_prev = d.linearSpeed();
    w_prev = d.angularSpeed();
    ASSERT_FALSE(d.stuck()) << d.stuckReason();
  }
  EXPECT_EQ(d.state(), DriveState::kArrived);
  EXPECT_LT((d.pose().translation().head<2>() - Vec2d(12, 11)).norm(), c.goal_tolerance_m + 1e-9);
  EXPECT_EQ(d.stuckEvents(), 0u);
  EXPECT_GT(max_v, 0.75);                     // it reaches its cruise speed on the straights...
  EXPECT_LE(max_v, c.max_linear_mps + 1e-9);  // ...and never exceeds it
  EXPECT_LE(max_w, c.max_angular_radps + 1e-9);
  EXPECT_LE(max_dv, c.max_linear_accel_mps2 * kDt + 1e-9);
  EXPECT_LE(max_dw, c.max_angular_accel_radps2 * kDt + 1e-9);
  EXPECT_GT(d.distanceDrivenM(), 21.0);
  EXPECT_LT(d.distanceDrivenM(), 23.0);
  // The pose stands on the floor with level attitude in a flat tunnel.
  EXPECT_NEAR(d.pose().translation().z(), 0.0, 1e-9);
  EXPECT_NEAR(d.pose().linear().col(2).z(), 1.0, 1e-9);
}

// A 90 degree bend in a tunnel 0.95 m wide, driven along the centre line: the gate's footprint
// (the 0.385 m disc on the 0.1 m grid) has a few centimetres to spare. A
// 0.8 m carrot that cuts the bend reaches the inner wall and stops; one that comes nearer at the
// bend (and slows for it) stays within max_path_deviation_m of the path and gets round.
TEST(GroundDriver, DrivesATightBendAsPlanned) {
  const World w = World::fromYamlString(
      "name: bend\nstart: {position: [1, 0, 0]}\n"
      "tunnels: [{name: t, points: [[0, 0, 0], [6, 0, 0], [6, 6, 0]], width_m: 0.95, "
      "height_m: 2.5}]\n");
  const TraversalCheck check(w, RobotModel::husky(), w.info().start_W);
  auto drive = [&](double max_deviation, double* worst) {
    GroundDriverConfig c;
    c.max_path_deviation_m = max_deviation;
    auto d = std::make_unique<GroundDriver>(check, c, w.info().start_W, 0.0);
    d->setPath({Vec3d(1, 0, 0), Vec3d(6, 0, 0), Vec3d(6, 5, 0)});
    *worst = 0.0;
    for (int i = 0; i < 3000 && d->state() != DriveState::kArrived && !d->stuck(); ++i) {
      d->step(kDt);
      // Distance to the L-shaped path.
      const Vec2d p = d->pose().translation().head<2>();
      const double to_first = std::hypot(std::max(0.0, p.x() - 6.0), p.y());
      const double to_second = std::hypot(p.x() - 6.0, std::max(0.0, -p.y()));
      *worst = std::max(*worst, std::min(to_first, to_second));
    }
    return d;
  };
  double worst = 0.0;
  const auto planned = drive(0.1, &worst);
  EXPECT_EQ(planned->state(), DriveState::kArrived) << planned->stuckReason();
  EXPECT_EQ(planned->stuckEvents(), 0u);
  EXPECT_LE(worst, 0.1);
  const auto cutting = drive(1e3, &worst);
  EXPECT_TRUE(cutting->stuck());
  EXPECT_GT(worst, 0.1);
}

TEST(PathTracker, TheCarrotComesNearerAtABend) {
  PathTracker<2> t;
  t.setPath({Vec2d(0, 0), Vec2d(4, 0), Vec2d(4, 4)});
  // On a straight stretch the carrot is the full lookahead along the path.
  double used = 0.0;
  EXPECT_TRUE(t.carrotWithin(Vec2d(1, 0), 0.8, 0.1, 0.1, &used).isApprox(Vec2d(1.8, 0)));
  EXPECT_DOUBLE_EQ(used, 0.8);
  // 0.5 m before the corner, 0.3 m of carrot round it would cut the corner by 0.26 m: the
  // carrot stops where the corner is 0.1 m from the line to it (x d / sqrt(x^2 + d^2) = 0.1).
  const Vec2d at(3.5, 0);
  const Vec2d c = t.carrotWithin(at, 0.8, 0.1, 0.1, &used);
  const double d = 0.1 * 0.5 / std::sqrt(0.25 - 0.01);
  EXPECT_NEAR(used, 0.5 + d, 0.01);
  EXPECT_NEAR(c.x(), 4.0, 1e-9);
  EXPECT_NEAR(c.y(), used - 0.5, 1e-9);
  const double off = std::abs((c - at).normalized().x() * (0.0 - at.y()) -
                              (c - at).normalized().y() * (4.0 - at.x()));
  EXPECT_LE(off, 0.1 + 1e-9);
  // A robot 0.3 m off the path steers back to it more steeply than the full lookahead would.
  const Vec2d off_path(1, 0.3);
  const Vec2d back = t.carrotWithin(off_path, 0.8, 0.1, 0.1, &used);
  EXPECT_LT(used, 0.8);
  EXPECT_GE(used, 0.1);
  EXPECT_NEAR(back.y(), 0.0, 1e-9);
}

TEST(GroundDriver, FollowsARampAndTiltsWithIt) {
  const World w = World::fromYamlString(
      "name: ramp\nstart: {position: [0, 0, 0]}\n"
      "chambers: [{min: [-2, -3, 0], max: [16, 3, 6]}]\n"
      "ramps: [{start: [3, 0, 0], yaw_deg: 0, slope_deg: 15, length_m: 6, width_m: 4, "
      "material: gravel}]\n");
  const TraversalCheck check(w, RobotModel::husky(), w.info().start_W);
  GroundDriver d(check, GroundDriverConfig(), w.info().start_W, 0.0);
  d.setGoal(Vec3d(6, 0, 0));
  for (int i = 0; i < 1500 && d.state() != DriveState::kArrived; ++i) d.step(kDt);
  ASSERT_EQ(d.state(), DriveState::kArrived) << d.stuckReason();
  const Vec3d p = d.pose().translation();
  EXPECT_NEAR(p.z(), (p.x() - 3.0) * std::tan(15 * M_PI / 180), 0.01);
  // Nose up on the ramp: the body x axis points upwards by the slope.
  EXPECT_NEAR(std::asin(d.pose().linear().col(0).z()), 15 * M_PI / 180, 0.02);
}

TEST(GroundDriver, RefusesBadInput) {
  const World w = World::fromYamlString(
      "name: c\nstart: {position: [1, 0, 0]}\n"
      "tunnels: [{name: t, points: [[0, 0, 0], [10, 0, 0]], width_m: 3.0, height_m: 2.5}]\n");
  const TraversalCheck check(w, RobotModel::husky(), w.info().start_W);
  GroundDriverConfig bad;
  bad.max_linear_mps = -1.0;
  EXPECT_THROW(GroundDriver(check, bad, w.info().start_W, 0.0), ConfigError);
  EXPECT_THROW(TraversalCheck(w, RobotModel::husky(), Vec3d(1, 5, 0)), std::invalid_argument);
  GroundDriver d(check, GroundDriverConfig(), w.info().start_W, 0.0);
  EXPECT_THROW(d.setGoal(Vec3d(NAN, 0, 0)), std::invalid_argument);
  EXPECT_THROW(d.step(0.0), std::invalid_argument);
  d.setPath({});
  d.step(kDt);
  EXPECT_EQ(d.state(), DriveState::kIdle);
  EXPECT_EQ(d.linearSpeed(), 0.0);
}

}  // namespace
}  // namespace me
