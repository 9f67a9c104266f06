// StallMonitor: a robot commanded along a path that does not move gets a keep-out on the path
// ahead of it after the timeout; progress, turning, standing orders and arrival reset the clock.
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/planning/stall_monitor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace me {
namespace {

const std::vector<Vec3d> kPath = {Vec3d(0, 0, 0.6), Vec3d(1, 0, 0.6), Vec3d(1, 3, 0.6)};

PlanarPose at(double x, double y, double yaw = 0.0) { return PlanarPose{Vec3d(x, y, 0.6), yaw}; }

TEST(StallMonitor, AStoppedRobotGetsAKeepOutAheadOnItsPath) {
  StallMonitor m(StallMonitorConfig{});
  const double timeout = m.config().timeout_s;
  // Cycles at 2 Hz with the robot pinned at (0.8, 0): nothing until the timeout has passed.
  std::optional<KeepOut> zone;
  double t = 0.0;
  for (; t < timeout - 1e-9; t += 0.5) {
    zone = m.update(t, at(0.8, 0.02), kPath);
    ASSERT_FALSE(zone) << t;
  }
  zone = m.update(t, at(0.8, 0.02), kPath);
  ASSERT_TRUE(zone);
  EXPECT_EQ(m.stalls(), 1u);
  // 0.5 m along the path from the robot's nearest point (0.8, 0): round the corner at (1, 0.3).
  EXPECT_NEAR(zone->center_W.x(), 1.0, 1e-9);
  EXPECT_NEAR(zone->center_W.y(), 0.3, 1e-9);
  EXPECT_NEAR(zone->center_W.z(), 0.6, 1e-9);
  EXPECT_DOUBLE_EQ(zone->radius_m, m.config().keepout_radius_m);
  // The clock restarted: still stuck, the next one comes a timeout later.
  EXPECT_FALSE(m.update(t + 0.5, at(0.8, 0.02), kPath));
  EXPECT_TRUE(m.update(t + timeout, at(0.8, 0.02), kPath));
  EXPECT_EQ(m.stalls(), 2u);
}

TEST(StallMonitor, ProgressTurningAndStandingOrdersAreNotStalls) {
  StallMonitorConfig c;
  c.timeout_s = 2.0;
  StallMonitor m(c);
  // Slow but steady progress: 0.1 m per second, so 0.2 m per timeout.
  for (double t = 0.0; t < 10.0; t += 0.5) {
    EXPECT_FALSE(m.update(t, at(0.1 * t, 0.0), {Vec3d(0, 0, 0.6), Vec3d(5, 0, 0.6)})) << t;
  }
  // Turning on the spot towards a path behind it.
  StallMonitor turn(c);
  for (double t = 0.0; t < 10.0; t += 0.5) {
    EXPECT_FALSE(turn.update(t, at(0, 0, 0.2 * t), kPath)) << t;
  }
  // Told to stand (empty path) or arrived (less than min_path_m left).
  StallMonitor stand(c);
  for (double t = 0.0; t < 10.0; t += 0.5) {
    EXPECT_FALSE(stand.update(t, at(0.8, 0.0), {})) << t;
    EXPECT_FALSE(stand.update(t + 0.1, at(1.0, 2.8), kPath)) << t;
  }
  EXPECT_EQ(stand.stalls(), 0u);
  // timeout_s = 0 switches it off.
  c.timeout_s = 0.0;
  StallMonitor off(c);
  for (double t = 0.0; t < 60.0; t += 0.5) EXPECT_FALSE(off.update(t, at(0.8, 0.0), kPath));
}

TEST(StallMonitor, KeepOutGeometry) {
  KeepOut k;
  k.center_W = Vec3d(1, 1, 0.6);
  k.radius_m = 0.3;
  k.half_height_m = 1.0;
  EXPECT_TRUE(k.contains(Vec3d(1.2, 1.2, 0.6)));
  EXPECT_FALSE(k.contains(Vec3d(1.3, 1.3, 0.6)));  // 0.42 m away
  EXPECT_FALSE(k.contains(Vec3d(1, 1, 2.0)));      // another level
  EXPECT_TRUE(k.intersects(Vec3d(0, 1.2, 0.6), Vec3d(2, 1.2, 0.6)));
  EXPECT_FALSE(k.intersects(Vec3d(0, 1.4, 0.6), Vec3d(2, 1.4, 0.6)));
  EXPECT_FALSE(k.intersects(Vec3d(0, 0, 0.6), Vec3d(0.5, 0.5, 0.6)));  // ends before it
  EXPECT_TRUE(insideAny({k}, Vec3d(1, 1, 0.6)));
  EXPECT_FALSE(crossesAny({}, Vec3d(0, 1, 0.6), Vec3d(2, 1, 0.6)));
}

TEST(StallMonitor, RefusesBadInput) {
  StallMonitorConfig bad;
  bad.min_progress_m = 0.0;
  EXPECT_THROW(StallMonitor{bad}, ConfigError);
  bad = StallMonitorConfig{};
  bad.timeout_s = -1.0;
  EXPECT_THROW(StallMonitor{bad}, ConfigError);
  StallMonitor m(StallMonitorConfig{});
  EXPECT_THROW(m.update(NAN, at(0, 0), kPath), std::invalid_argument);
  EXPECT_THROW(m.update(0.0, at(NAN, 0), kPath), std::invalid_argument);
}

}  // namespace
}  // namespace me
