// AerialDriver against the ground truth: it rides on the ground robot until launched, climbs to
// its flight height, flies over the stairs of stairs_gallery that stop the Husky, never exceeds
// its speed limit, never comes closer to the rock than radius + margin, and lands when its
// endurance is spent.
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/mission/aerial_driver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace me {
namespace {

constexpr double kDt = 0.02;

World corridor() {
  return World::fromYamlString(
      "name: corridor\nstart: {position: [1, 0, 0]}\n"
      "tunnels: [{name: t, points: [[0, 0, 0], [30, 0, 0]], width_m: 4.0, height_m: 3.0}]\n");
}

/// Steps until the state is `s` or t_max; returns the time taken.
double runUntil(AerialDriver* d, AerialState s, double t_max, const Transform& T_W_G) {
  double t = 0;
  for (; t < t_max && d->state() != s; t += kDt) d->step(kDt, T_W_G);
  return t;
}

/// Launches a mounted drone and steps it until it flies at its cruise height.
void takeOff(AerialDriver* d, const Transform& T_W_G) {
  d->launch();
  runUntil(d, AerialState::kFlying, 20.0, T_W_G);
}

/// Sets `wp` as the way point and steps until the drone is within its goal tolerance of it or
/// `t_max` has passed; true if it got there.
bool flyTo(AerialDriver* d, const Vec3d& wp, const Transform& T_W_G, double t_max = 40.0) {
  const double tolerance = d->config().goal_tolerance_m;
  d->setWaypoint(wp);
  for (double t = 0; t < t_max && (d->pose().translation() - wp).norm() > tolerance; t += kDt) {
    d->step(kDt, T_W_G);
  }
  return (d->pose().translation() - wp).norm() <= tolerance;
}

TEST(AerialDriver, RidesOnTheGroundRobotUntilLaunched) {
  const World w = corridor();
  AerialDriverConfig c;
  const Transform T0 = makeTransformXyzYaw(1, 0, 0, 0.3);
  AerialDriver d(w, c, T0);
  d.setWaypoint(Vec3d(20, 0, 1.2));  // ignored while mounted
  const Transform T1 = makeTransformXyzYaw(5, 0.5, 0, -0.4);
  for (int i = 0; i < 100; ++i) d.step(kDt, T1);
  EXPECT_EQ(d.state(), AerialState::kMounted);
  EXPECT_LT((d.pose().translation() - T1 * c.mount_xyz_m).norm(), 1e-12);
  EXPECT_NEAR(yawOf(d.pose()), -0.4, 1e-12);
  EXPECT_EQ(d.flightTimeS(), 0.0);

  ASSERT_TRUE(d.launch());
  EXPECT_FALSE(d.launch());  // once only
  runUntil(&d, AerialState::kFlying, 20.0, T1);
  ASSERT_EQ(d.state(), AerialState::kFlying);
  EXPECT_NEAR(d.pose().translation().z(), c.flight_height_m, 0.03);
  EXPECT_NEAR(d.pose().translation().x(),
              5.0 + c.mount_xyz_m.x() * std::cos(-0.4) - c.mount_xyz_m.y() * std::sin(-0.4), 1e-9);
  // The ground robot drives away: the drone no longer follows it.
  const Vec3d before = d.pose().translation();
  d.clearWaypoint();
  for (int i = 0; i < 50; ++i) d.step(kDt, makeTransformXyzYaw(9, 0, 0, 0));
  EXPECT_LT((d.pose().translation() - before).norm(), 0.01);
}

TEST(AerialDriver, RespectsTheSpeedLimitAndReachesItsWayPoint) {
  const World w = corridor();
  AerialDriverConfig c;
  c.max_speed_mps = 0.8;
  const Transform T = makeTransformXyzYaw(2, 0, 0, 0);
  AerialDriver d(w, c, T);
  takeOff(&d, T);
  d.setWaypoint(Vec3d(25, 1.0, 1.8));
  double max_speed = 0, max_vz = 0, max_accel = 0;
  Vec3d v_prev = d.velocity();
  double t = 0;
  for (; t < 60 && (d.pose().translation() - Vec3d(25, 1.0, 1.8)).norm() > c.goal_tolerance_m;
       t += kDt) {
    d.step(kDt, T);
    max_speed = std::max(max_speed, d.velocity().norm());
    max_vz = std::max(max_vz, std::abs(d.velocity().z()));
    max_accel = std::max(max_accel, (d.velocity() - v_prev).norm() / kDt);
    v_prev = d.velocity();
  }
  EXPECT_LT((d.pose().translation() - Vec3d(25, 1.0, 1.8)).norm(), c.goal_tolerance_m);
  EXPECT_GT(max_speed, 0.75);
  EXPECT_LE(max_speed, c.max_speed_mps + 1e-9);
  EXPECT_LE(max_vz, c.max_vertical_mps + 1e-9);
  EXPECT_LE(max_accel, c.max_accel_mps2 + 1e-6);
  EXPECT_GT(t, 23.0 / c.max_speed_mps);                       // 23 m at ≤ 0.8 m/s
  EXPECT_NEAR(yawOf(d.pose()), std::atan2(1.0, 23.0), 0.05);  // faces the motion
  EXPECT_EQ(d.refusedSteps(), 0u);
  EXPECT_GE(d.minClearanceM(), c.radius_m + c.clearance_margin_m);
}

// A path around a bend is flown along the path; the straight line to its end would cut the rock.
TEST(AerialDriver, FollowsAPathAroundABendThatAWayPointWouldCut) {
  const World w = World::fromYamlString(
      "name: bend\nstart: {position: [1, 0, 0]}\n"
      "tunnels: [{name: t, points: [[0, 0, 0], [10, 0, 0], [10, 10, 0]], width_m: 3.0, "
      "height_m: 3.0}]\n");
  AerialDriverConfig c;
  const Transform T = makeTransformXyzYaw(2, 0, 0, 0);
  const Vec3d end(10, 8, 1.2);
  // Steps at which the drone's ball (radius and margin, 3 % less for the check's own margin) is
  // not free of rock; the signed distance is only a bound where the two legs join.
  const double need = c.radius_m + c.clearance_margin_m;
  int touches = 0;
  auto fly = [&](bool as_path, double* max_off_path) {
    touches = 0;
    AerialDriver d(w, c, T);
    takeOff(&d, T);
    if (as_path) {
      d.setPath({d.pose().translation(), Vec3d(10, 0, 1.2), end});
    } else {
      d.setWaypoint(end);
    }
    *max_off_path = 0;
    for (double t = 0; t < 40 && (d.pose().translation() - end).norm() > c.goal_tolerance_m;
         t += kDt) {
      d.step(kDt, T);
      const Vec3d p = d.pose().translation();
      // Distance to the polyline: the nearer of the two legs.
      const double leg1 = std::hypot(p.y(), p.z() - 1.2) + std::max(0.0, p.x() - 10.0);
      const double leg2 = std::hypot(p.x() - 10.0, p.z() - 1.2) + std::max(0.0, -p.y());
      *max_off_path = std::max(*max_off_path, std::min(leg1, leg2));
      if (!w.ballFree(p, need / 1.03 - 1e-3)) ++touches;
    }
    return d;
  };
  double off = 0;
  const AerialDriver along = fly(true, &off);
  EXPECT_LT((along.pose().translation() - end).norm(), c.goal_tolerance_m);
  EXPECT_EQ(along.refusedSteps(), 0u);
  EXPECT_LE(off, c.lookahead_m);
  EXPECT_GE(along.minClearanceM(), c.radius_m + c.clearance_margin_m);
  // The same end as a single way point: the drone heads into the rock, its steps are refused,
  // and only the guard's slide along the wall (far off the path) takes it round the corner.
  const AerialDriver cut = fly(false, &off);
  EXPECT_GT(cut.refusedSteps(), 0u);
  EXPECT_GT(off, 1.0);
  EXPECT_EQ(touches, 0);
}

TEST(AerialDriver, NeverComesCloserToTheRockThanRadiusPlusMargin) {
  const World w = corridor();
  AerialDriverConfig c;
  const Transform T = makeTransformXyzYaw(5, 0, 0, 0);
  AerialDriver d(w, c, T);
  takeOff(&d, T);
  d.setWaypoint(Vec3d(8, 6, 1.2));  // in the rock beyond the wall at y = 2
  for (int i = 0; i < 1000; ++i) d.step(kDt, T);
  const double need = c.radius_m + c.clearance_margin_m;
  EXPECT_GE(d.minClearanceM(), need);
  EXPECT_GT(d.refusedSteps(), 0u);
  EXPECT_TRUE(d.blocked());
  EXPECT_NE(d.message().find("refused: clearance"), std::string::npos) << d.message();
  EXPECT_GT(w.signedDistance(d.pose().translation()), need);
  EXPECT_LT(w.signedDistance(d.pose().translation()), need + 0.1);  // it got as close as allowed
  // And into the roof (3 m): refused too.
  d.setWaypoint(Vec3d(5, 0, 5.0));
  for (int i = 0; i < 500; ++i) d.step(kDt, T);
  EXPECT_LT(d.pose().translation().z(), 3.0 - need + 1e-9);
  EXPECT_GE(d.minClearanceM(), need);
}

// A way point just above the allowed height under the roof: the guard refuses the climb but the
// drone slides along the roof to below the way point instead of stopping dead.
TEST(AerialDriver, SlidesAlongTheRoofWhereAStepWouldComeTooClose) {
  const World w = corridor();
  AerialDriverConfig c;
  const Transform T = makeTransformXyzYaw(5, 0, 0, 0);
  AerialDriver d(w, c, T);
  takeOff(&d, T);
  d.setWaypoint(Vec3d(20, 0, 2.9));  // the roof is at 3 m: 2.65 m is the highest allowed
  for (int i = 0; i < 2000; ++i) d.step(kDt, T);
  const double need = c.radius_m + c.clearance_margin_m;
  EXPECT_GT(d.refusedSteps(), 0u);
  EXPECT_GE(d.minClearanceM(), need);
  EXPECT_NEAR(d.pose().translation().x(), 20.0, 0.3);
  EXPECT_GT(d.pose().translation().z(), 3.0 - need - 0.1);
}

TEST(AerialDriver, LandsWhenItsEnduranceIsSpent) {
  const World w = corridor();
  AerialDriverConfig c;
  c.endurance_s = 20.0;
  const Transform T = makeTransformXyzYaw(2, 0, 0, 0);
  AerialDriver d(w, c, T);
  d.launch();
  d.setWaypoint(Vec3d(28, 0, 1.5));  // farther than 20 s of flight
  double t = 0;
  for (; t < 19.9; t += kDt) d.step(kDt, T);
  EXPECT_TRUE(d.airborne());
  EXPECT_NEAR(d.enduranceLeftS(), 0.1, 0.03);
  runUntil(&d, AerialState::kLanded, 30.0, T);
  ASSERT_EQ(d.state(), AerialState::kLanded);
  EXPECT_NEAR(d.flightTimeS(), c.endurance_s, kDt + 1e-9);
  EXPECT_EQ(d.enduranceLeftS(), 0.0);
  EXPECT_NEAR(d.pose().translation().z(), c.landed_height_m, 0.03);
  EXPECT_NE(d.message().find("landed"), std::string::npos);
  // A landed drone stays where it is.
  const Vec3d p = d.pose().translation();
  for (int i = 0; i < 200; ++i) d.step(kDt, T);
  EXPECT_LT((d.pose().translation() - p).norm(), 1e-12);
  EXPECT_FALSE(d.launch());
}

TEST(AerialDriver, FliesOverTheStairsThatStopTheHusky) {
  const World w =
      World::fromYamlFile(std::string(ME_SOURCE_DIR) + "/config/worlds/stairs_gallery.yaml");
  AerialDriverConfig c;
  const Transform T = makeTransformXyzYaw(28.8, 0, 0, 0);  // where the Husky stops
  AerialDriver d(w, c, T);
  takeOff(&d, T);
  for (const Vec3d& wp :
       {Vec3d(32, 0, 3.0), Vec3d(34, 0, 4.0), Vec3d(40, 0, 4.2), Vec3d(47, 0, 4.2)}) {
    EXPECT_TRUE(flyTo(&d, wp, T)) << d.message();
  }
  EXPECT_EQ(d.refusedSteps(), 0u);
  EXPECT_GE(d.minClearanceM(), c.radius_m + c.clearance_margin_m);
  EXPECT_GT(d.distanceFlownM(), 18.0);
}

// A shaft whose foot is 0.3 m into a 3 m tunnel's roof (world_gen's shaft family): the drone
// climbs from the tunnel up the shaft. The world's signed distance is only a bound in the seam
// (below the 0.35 m radius and margin there), and had held every drone under the roof.
TEST(AerialDriver, ClimbsFromATunnelUpAShaft) {
  const World w = World::fromYamlString(
      "name: shaft\nstart: {position: [1, 0, 0]}\n"
      "tunnels: [{name: t, points: [[0, 0, 0], [10, 0, 0]], width_m: 4.0, height_m: 3.0}]\n"
      "shafts: [{center: [5, 0], z_min: 2.7, z_max: 7.0, radius_m: 1.3}]\n");
  AerialDriverConfig c;
  const Transform T = makeTransformXyzYaw(4, 0, 0, 0);
  AerialDriver d(w, c, T);
  takeOff(&d, T);
  for (const Vec3d& wp : {Vec3d(5, 0, 1.5), Vec3d(5, 0, 5.5)}) {
    EXPECT_TRUE(flyTo(&d, wp, T)) << d.message();
  }
  EXPECT_GT(d.pose().translation().z(), 5.0);
}

TEST(AerialDriver, RefusesBadConfig) {
  const World w = corridor();
  AerialDriverConfig c;
  c.endurance_s = 0.0;
  EXPECT_THROW(AerialDriver(w, c, Transform::Identity()), ConfigError);
  c = AerialDriverConfig();
  c.max_vertical_mps = 2.0 * c.max_speed_mps;
  EXPECT_THROW(AerialDriver(w, c, Transform::Identity()), ConfigError);
  c = AerialDriverConfig();
  c.lookahead_m = 0.0;
  EXPECT_THROW(AerialDriver(w, c, Transform::Identity()), ConfigError);
  AerialDriver d(w, AerialDriverConfig(), makeTransformXyzYaw(2, 0, 0, 0));
  EXPECT_THROW(d.setWaypoint(Vec3d(0, NAN, 0)), std::invalid_argument);
  EXPECT_THROW(d.setPath({Vec3d(1, 0, 1), Vec3d(NAN, 0, 1)}), std::invalid_argument);
  EXPECT_THROW(d.step(-1.0, Transform::Identity()), std::invalid_argument);
}

}  // namespace
}  // namespace me
