// floorEndAlong (the observed-floor rule) against floors whose end is known by construction: a
// pit's rim, a drop, a rise, LiDAR ring gaps that must be bridged, the unseen floor under the
// robot, stairs going up, a drop beside the path, the last footprint over a rim.
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/planning/floor_along_path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <optional>

namespace me {
namespace {

/// A terrain map whose floor height is a function of x (nullopt: unknown).
class FloorOfX : public TerrainMap {
 public:
  explicit FloorOfX(std::function<std::optional<double>(double)> h) : h_(std::move(h)) {}
  std::optional<double> groundHeight(double x, double /*y*/, double /*z*/) const override {
    return h_(x);
  }
  FootprintStats geometricFootprint(const PlanarPose&, double, double) const override {
    return FootprintStats{};
  }

 private:
  std::function<std::optional<double>(double)> h_;
};

const double kInf = std::numeric_limits<double>::infinity();
// 0.05 m samples, 0.10 m steps; these floors are level across, so the tracks see what the
// centre line does. Gaps up to 1.5 m are bridged here (the shipped 0.5 m: BridgesOnlyShortGaps),
// and the last node's footprint is not reached past (TheLastFootprintReachesAhead).
FloorRuleConfig ringConfig() {
  FloorRuleConfig c;
  c.max_gap_m = 1.5;
  c.reach_ahead_m = 0.0;
  return c;
}
const FloorRuleConfig kConfig = ringConfig();

// A straight path along x from x0 to x1 with nodes every 0.5 m (the planner's eval spacing).
Path3d straight(double x0, double x1) {
  Path3d p;
  for (double x = x0; x <= x1 + 1e-9; x += 0.5) p.push_back(Vec3d(x, 0.0, 0.5));
  return p;
}

TEST(FloorEndAlong, ALevelFloorDoesNotEnd) {
  const FloorOfX level([](double) { return 0.0; });
  EXPECT_EQ(floorEndAlong(straight(0, 8), level, kConfig).at_m, kInf);
  EXPECT_EQ(floorEndAlong({}, level, kConfig).at_m, kInf);
  EXPECT_EQ(floorEndAlong({Vec3d(1, 0, 0)}, level, kConfig).at_m, kInf);
}

TEST(FloorEndAlong, EndsAtAPitsRimWhoseFloorIsUnseen) {
  // Rim at x = 3.25; the pit's floor is not seen until x = 5.75, then floor at -2 m or at 0.
  for (const double beyond : {-2.0, 0.0}) {
    const FloorOfX pit([&](double x) -> std::optional<double> {
      if (x < 3.25) return 0.0;
      if (x < 5.75) return std::nullopt;
      return beyond;
    });
    EXPECT_NEAR(floorEndAlong(straight(0, 8), pit, kConfig).at_m, 3.25, kConfig.step_m + 1e-9)
        << beyond;
  }
  // The path ends over the unseen floor: it ends at the rim too.
  const FloorOfX open([](double x) -> std::optional<double> {
    return x < 3.25 ? std::optional<double>(0.0) : std::nullopt;
  });
  EXPECT_NEAR(floorEndAlong(straight(0, 4), open, kConfig).at_m, 3.25, kConfig.step_m + 1e-9);
}

TEST(FloorEndAlong, AShortGapBeforeLowerFloorIsAPit) {
  const FloorOfX pit([](double x) -> std::optional<double> {
    if (x < 2.0) return 0.0;
    if (x < 2.6) return std::nullopt;
    return -1.0;
  });
  EXPECT_NEAR(floorEndAlong(straight(0, 6), pit, kConfig).at_m, 2.0, kConfig.step_m + 1e-9);
}

TEST(FloorEndAlong, EndsWhereTheFloorDrops) {
  const FloorOfX ledge([](double x) { return x < 2.02 ? 0.0 : -0.4; });
  EXPECT_NEAR(floorEndAlong(straight(0, 6), ledge, kConfig).at_m, 2.02, kConfig.step_m + 1e-9);
  // A drop within the step limit (a slope down, a step the Husky's wheels take) does not end it.
  const FloorOfX step([](double x) { return x < 2.02 ? 0.0 : -0.08; });
  EXPECT_EQ(floorEndAlong(straight(0, 6), step, kConfig).at_m, kInf);
}

TEST(FloorEndAlong, BridgesTheGapsBetweenLidarRings) {
  // Rings every 1 m with 0.6 m of unseen floor between them (a slight bump on each ring).
  const FloorOfX rings([](double x) -> std::optional<double> {
    const double f = x - std::floor(x);
    if (f > 0.2 && f < 0.8) return std::nullopt;
    return 0.02 * std::sin(3.0 * x);
  });
  EXPECT_EQ(floorEndAlong(straight(0, 9), rings, kConfig).at_m, kInf);
  // The same gaps are a floor's end when nothing is bridged.
  FloorRuleConfig strict;
  strict.max_gap_m = 0.0;
  EXPECT_NEAR(floorEndAlong(straight(0, 9), rings, strict).at_m, 0.2, strict.step_m + 1e-9);
}

TEST(FloorEndAlong, SkipsTheUnseenFloorUnderTheRobot) {
  // The LiDAR does not see the floor within 1.7 m of it: the floor starts there.
  const FloorOfX blind([](double x) -> std::optional<double> {
    return x < 1.7 ? std::nullopt : std::optional<double>(0.0);
  });
  EXPECT_EQ(floorEndAlong(straight(0, 6), blind, kConfig).at_m, kInf);
  const FloorOfX nothing([](double) { return std::nullopt; });
  EXPECT_EQ(floorEndAlong(straight(0, 6), nothing, kConfig).at_m, kInf);
}

// Stairs going up end the floor at their first riser (0.2 m > the 0.10 m step limit): an observed
// barrier, as their T^g says too.
TEST(FloorEndAlong, StairsGoingUpEndItAtTheFirstRiser) {
  const FloorOfX stairs([](double x) {  // 0.2 m rises every 0.27 m from x = 3
    return x < 3.0 ? 0.0 : 0.2 * (1.0 + std::floor((x - 3.0) / 0.27));
  });
  const FloorEnd e = floorEndAlong(straight(0, 7), stairs, kConfig);
  EXPECT_EQ(e.kind, FloorEnd::Kind::kRise);
  EXPECT_NEAR(e.at_m, 3.0, kConfig.step_m + 1e-9);
}

TEST(FloorEndAlong, MeasuresAlongABentPath) {
  const FloorOfX rim([](double x) -> std::optional<double> {
    return x < 2.0 ? std::optional<double>(0.0) : std::nullopt;
  });
  // 1 m along y, then along x from x = 0: the rim is 1 + 2 m of path from the root.
  const Path3d bent = {Vec3d(0, -1, 0), Vec3d(0, 0, 0), Vec3d(1, 0, 0), Vec3d(2.5, 0, 0),
                       Vec3d(4, 0, 0)};
  EXPECT_NEAR(floorEndAlong(bent, rim, kConfig).at_m, 3.0, kConfig.step_m + 1e-9);
}

TEST(FloorEndAlong, ANonFinitePointEndsTheFloorAndABadConfigThrows) {
  const FloorOfX level([](double) { return 0.0; });
  Path3d p = straight(0, 4);
  p[3] = Vec3d(std::nan(""), 0, 0);
  EXPECT_NEAR(floorEndAlong(p, level, kConfig).at_m, 1.0, 1e-9);
  FloorRuleConfig bad;
  bad.step_m = 0.0;
  EXPECT_THROW(floorEndAlong(straight(0, 4), level, bad).at_m, ConfigError);
  bad = FloorRuleConfig{};
  bad.max_gap_m = std::nan("");
  EXPECT_THROW(floorEndAlong(straight(0, 4), level, bad).at_m, ConfigError);
}

/// A terrain map whose floor height is a function of (x, y) (nullopt: unknown).
class FloorOfXY : public TerrainMap {
 public:
  explicit FloorOfXY(std::function<std::optional<double>(double, double)> h) : h_(std::move(h)) {}
  std::optional<double> groundHeight(double x, double y, double /*z*/) const override {
    return h_(x, y);
  }
  FootprintStats geometricFootprint(const PlanarPose&, double, double) const override {
    return FootprintStats{};
  }

 private:
  std::function<std::optional<double>(double, double)> h_;
};

TEST(FloorEndAlong, SaysWhyTheFloorEnds) {
  const FloorOfX ledge([](double x) { return x < 2.02 ? 0.0 : -0.4; });
  EXPECT_EQ(floorEndAlong(straight(0, 6), ledge, kConfig).kind, FloorEnd::Kind::kDrop);
  EXPECT_TRUE(floorEndAlong(straight(0, 6), ledge, kConfig).observed());
  const FloorOfX platform([](double x) { return x < 2.02 ? 0.0 : 0.8; });  // a platform's side
  const FloorEnd rise = floorEndAlong(straight(0, 6), platform, kConfig);
  EXPECT_EQ(rise.kind, FloorEnd::Kind::kRise);
  EXPECT_NEAR(rise.at_m, 2.02, kConfig.step_m + 1e-9);
  const FloorOfX open([](double x) -> std::optional<double> {
    return x < 3.25 ? std::optional<double>(0.0) : std::nullopt;
  });
  const FloorEnd unseen = floorEndAlong(straight(0, 6), open, kConfig);
  EXPECT_EQ(unseen.kind, FloorEnd::Kind::kUnobserved);
  EXPECT_FALSE(unseen.observed());
  const FloorOfX level([](double) { return 0.0; });
  EXPECT_EQ(floorEndAlong(straight(0, 6), level, kConfig).kind, FloorEnd::Kind::kNone);
}

TEST(FloorEndAlong, TheShippedRuleBridgesOnlyShortGaps) {
  const FloorRuleConfig shipped;
  EXPECT_DOUBLE_EQ(shipped.max_gap_m, 0.5);
  // 0.3 m gaps (a ring beyond the gap fill) are bridged; 0.7 m of unseen floor is a crack.
  const auto gaps = [](double width) {
    return FloorOfX([width](double x) -> std::optional<double> {
      const double f = x - std::floor(x);
      if (x > 0.5 && f > 0.2 && f < 0.2 + width) return std::nullopt;
      return 0.0;
    });
  };
  EXPECT_EQ(floorEndAlong(straight(0, 6), gaps(0.3), shipped).at_m, kInf);
  const FloorEnd crack = floorEndAlong(straight(0, 6), gaps(0.7), shipped);
  EXPECT_EQ(crack.kind, FloorEnd::Kind::kUnobserved);
  EXPECT_NEAR(crack.at_m, 1.25, shipped.step_m + 1e-9);
}

TEST(FloorEndAlong, AWheelTrackOverADropEndsIt) {
  // A ledge along the path's left side: y > 0.25 is 1 m lower from x = 2 on.
  const FloorOfXY ledge([](double x, double y) -> std::optional<double> {
    return (x > 2.0 && y > 0.25) ? -1.0 : 0.0;
  });
  const FloorEnd e = floorEndAlong(straight(0, 6), ledge, FloorRuleConfig{});
  EXPECT_EQ(e.kind, FloorEnd::Kind::kDrop);
  EXPECT_NEAR(e.at_m, 2.0, 0.05 + 1e-9);
  FloorRuleConfig centre_only;
  centre_only.track_offset_m = 0.0;
  EXPECT_EQ(floorEndAlong(straight(0, 6), ledge, centre_only).at_m, kInf);
  // A low step beside the path (0.15 m, below the body capsule) under a track ends it too: the
  // Husky's wheel would have to climb it. A track on the same floor as the centre line does not.
  const FloorOfXY side_step([](double x, double y) { return (x > 2.0 && y > 0.25) ? 0.15 : 0.0; });
  const FloorEnd rise = floorEndAlong(straight(0, 6), side_step, FloorRuleConfig{});
  EXPECT_EQ(rise.kind, FloorEnd::Kind::kRise);
  EXPECT_NEAR(rise.at_m, 2.0, 0.05 + 1e-9);
  const FloorOfXY level([](double, double) { return 0.0; });
  EXPECT_EQ(floorEndAlong(straight(0, 6), level, FloorRuleConfig{}).at_m, kInf);
}

TEST(FloorEndAlong, TheLastFootprintReachesAhead) {
  // The path ends 0.3 m before a rim: its last footprint reaches 0.2 m over it.
  const FloorOfX rim([](double x) -> std::optional<double> {
    return x < 4.3 ? std::optional<double>(0.0) : std::nullopt;
  });
  const FloorEnd e = floorEndAlong(straight(0, 4), rim, FloorRuleConfig{});
  EXPECT_EQ(e.kind, FloorEnd::Kind::kUnobserved);
  EXPECT_NEAR(e.at_m, 4.3, 0.05 + 1e-9);
  FloorRuleConfig no_reach;
  no_reach.reach_ahead_m = 0.0;
  EXPECT_EQ(floorEndAlong(straight(0, 4), rim, no_reach).at_m, kInf);
}

TEST(FloorRule, DrivableNodesStopTheClearanceBeforeTheEnd) {
  const FloorRuleConfig c;
  FloorEnd end;
  EXPECT_EQ(drivableLength(end, c), kInf);
  end.at_m = 3.3;
  EXPECT_NEAR(drivableLength(end, c), 2.5, 1e-12);
  const Path3d p = straight(0, 6);       // nodes every 0.5 m
  EXPECT_EQ(drivableNodes(p, 2.5), 6u);  // x = 0 ... 2.5
  EXPECT_EQ(drivableNodes(p, kInf), p.size());
  EXPECT_EQ(drivableNodes(p, -1.0), 1u);  // the root: the robot stands there
  EXPECT_EQ(drivableNodes({}, 1.0), 0u);
  FloorRuleConfig bad;
  bad.max_step_m = 0.0;
  EXPECT_THROW(bad.validate(), ConfigError);
  bad = FloorRuleConfig{};
  bad.clearance_m = -0.1;
  EXPECT_THROW(bad.validate(), ConfigError);
}

}  // namespace
}  // namespace me
