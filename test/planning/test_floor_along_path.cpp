// floorEndAlong against floors whose end is known by construction: a pit's rim, a drop, LiDAR
// ring gaps that must be bridged, the unseen floor under the robot, stairs going up.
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
const FloorEndConfig kConfig;  // 0.05 m samples, 1.5 m gaps, 0.25 m drops

// A straight path along x from x0 to x1 with nodes every 0.5 m (the planner's eval spacing).
Path3d straight(double x0, double x1) {
  Path3d p;
  for (double x = x0; x <= x1 + 1e-9; x += 0.5) p.push_back(Vec3d(x, 0.0, 0.5));
  return p;
}

TEST(FloorEndAlong, ALevelFloorDoesNotEnd) {
  const FloorOfX level([](double) { return 0.0; });
  EXPECT_EQ(floorEndAlong(straight(0, 8), level, kConfig), kInf);
  EXPECT_EQ(floorEndAlong({}, level, kConfig), kInf);
  EXPECT_EQ(floorEndAlong({Vec3d(1, 0, 0)}, level, kConfig), kInf);
}

TEST(FloorEndAlong, EndsAtAPitsRimWhoseFloorIsUnseen) {
  // Rim at x = 3.25; the pit's floor is not seen until x = 5.75, then floor at -2 m or at 0.
  for (const double beyond : {-2.0, 0.0}) {
    const FloorOfX pit([&](double x) -> std::optional<double> {
      if (x < 3.25) return 0.0;
      if (x < 5.75) return std::nullopt;
      return beyond;
    });
    EXPECT_NEAR(floorEndAlong(straight(0, 8), pit, kConfig), 3.25, kConfig.step_m + 1e-9) << beyond;
  }
  // The path ends over the unseen floor: it ends at the rim too.
  const FloorOfX open([](double x) -> std::optional<double> {
    return x < 3.25 ? std::optional<double>(0.0) : std::nullopt;
  });
  EXPECT_NEAR(floorEndAlong(straight(0, 4), open, kConfig), 3.25, kConfig.step_m + 1e-9);
}

TEST(FloorEndAlong, AShortGapBeforeLowerFloorIsAPit) {
  const FloorOfX pit([](double x) -> std::optional<double> {
    if (x < 2.0) return 0.0;
    if (x < 2.6) return std::nullopt;
    return -1.0;
  });
  EXPECT_NEAR(floorEndAlong(straight(0, 6), pit, kConfig), 2.0, kConfig.step_m + 1e-9);
}

TEST(FloorEndAlong, EndsWhereTheFloorDrops) {
  const FloorOfX ledge([](double x) { return x < 2.02 ? 0.0 : -0.4; });
  EXPECT_NEAR(floorEndAlong(straight(0, 6), ledge, kConfig), 2.02, kConfig.step_m + 1e-9);
  // A drop within max_drop_m (a slope down, a small step) does not end it.
  const FloorOfX step([](double x) { return x < 2.02 ? 0.0 : -0.2; });
  EXPECT_EQ(floorEndAlong(straight(0, 6), step, kConfig), kInf);
}

TEST(FloorEndAlong, BridgesTheGapsBetweenLidarRings) {
  // Rings every 1 m with 0.6 m of unseen floor between them (a slight bump on each ring).
  const FloorOfX rings([](double x) -> std::optional<double> {
    const double f = x - std::floor(x);
    if (f > 0.2 && f < 0.8) return std::nullopt;
    return 0.02 * std::sin(3.0 * x);
  });
  EXPECT_EQ(floorEndAlong(straight(0, 9), rings, kConfig), kInf);
  // The same gaps are a floor's end when nothing is bridged.
  FloorEndConfig strict;
  strict.max_gap_m = 0.0;
  EXPECT_NEAR(floorEndAlong(straight(0, 9), rings, strict), 0.2, strict.step_m + 1e-9);
}

TEST(FloorEndAlong, SkipsTheUnseenFloorUnderTheRobot) {
  // The LiDAR does not see the floor within 1.7 m of it: the floor starts there.
  const FloorOfX blind([](double x) -> std::optional<double> {
    return x < 1.7 ? std::nullopt : std::optional<double>(0.0);
  });
  EXPECT_EQ(floorEndAlong(straight(0, 6), blind, kConfig), kInf);
  const FloorOfX nothing([](double) { return std::nullopt; });
  EXPECT_EQ(floorEndAlong(straight(0, 6), nothing, kConfig), kInf);
}

TEST(FloorEndAlong, StairsGoingUpDoNotEndIt) {
  const FloorOfX stairs([](double x) {  // 0.2 m rises every 0.27 m from x = 3
    return x < 3.0 ? 0.0 : 0.2 * (1.0 + std::floor((x - 3.0) / 0.27));
  });
  EXPECT_EQ(floorEndAlong(straight(0, 7), stairs, kConfig), kInf);
}

TEST(FloorEndAlong, MeasuresAlongABentPath) {
  const FloorOfX rim([](double x) -> std::optional<double> {
    return x < 2.0 ? std::optional<double>(0.0) : std::nullopt;
  });
  // 1 m along y, then along x from x = 0: the rim is 1 + 2 m of path from the root.
  const Path3d bent = {Vec3d(0, -1, 0), Vec3d(0, 0, 0), Vec3d(1, 0, 0), Vec3d(2.5, 0, 0),
                       Vec3d(4, 0, 0)};
  EXPECT_NEAR(floorEndAlong(bent, rim, kConfig), 3.0, kConfig.step_m + 1e-9);
}

TEST(FloorEndAlong, ANonFinitePointEndsTheFloorAndABadConfigThrows) {
  const FloorOfX level([](double) { return 0.0; });
  Path3d p = straight(0, 4);
  p[3] = Vec3d(std::nan(""), 0, 0);
  EXPECT_NEAR(floorEndAlong(p, level, kConfig), 1.0, 1e-9);
  FloorEndConfig bad;
  bad.step_m = 0.0;
  EXPECT_THROW(floorEndAlong(straight(0, 4), level, bad), ConfigError);
  bad = FloorEndConfig{};
  bad.max_gap_m = std::nan("");
  EXPECT_THROW(floorEndAlong(straight(0, 4), level, bad), ConfigError);
}

}  // namespace
}  // namespace me
