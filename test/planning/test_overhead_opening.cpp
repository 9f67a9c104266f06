// Openings overhead (overhead_opening.h: shafts) on hand-built TSDF maps: a dead-end
// tunnel (floor 0, ceiling 2.8 m) with a shaft of radius 1.2 m over its end, observed as the ground
// robot's LiDAR leaves it (the shaft's air up to 3.8 m, unknown above), against the ceilings that
// must not read as openings: a closed one, one not observed yet, a vault lower than the rise.
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/planning/grid_terrain_map.h"
#include "marsupial_explorer/planning/hierarchical_planner.h"
#include "marsupial_explorer/planning/overhead_opening.h"
#include "marsupial_explorer/planning/tsdf_volumetric_map.h"
#include "tsdf_corridors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

namespace me {
namespace {

using test::CorridorTsdfWorld;
using test::Rect;
using test::Shaft;

/// The tunnel along x from -1 to 6.5 m, 3.5 m wide; a shaft over its end at x = 6 if `shaft`.
CorridorTsdfWorld deadEnd(bool shaft, double shaft_top_m = 7.0) {
  CorridorTsdfWorld w;
  w.corridors = {Rect{-1.0, 6.5, -1.75, 1.75}};
  w.ceiling_m = 2.8;
  w.voxel_m = 0.1;
  w.known_radius_m = 9.0;
  if (shaft) w.shafts = {Shaft{6.0, 0.0, 1.2, shaft_top_m, std::min(3.8, shaft_top_m + 0.3)}};
  return w;
}

TEST(OverheadOpening, AShaftOverTheNodeIsAnOpeningAboveTheCeilingAround) {
  const Layer layer = deadEnd(true).layer();
  const TsdfVolumetricMap map(layer, TsdfVolumetricMap::Config{});
  const OverheadOpeningConfig c;
  for (const Vec3d node : {Vec3d(6.0, 0.0, 0.6), Vec3d(5.3, 0.4, 0.6)}) {
    const auto opening = overheadOpening(node, map, c);
    ASSERT_TRUE(opening) << node.transpose();
    EXPECT_NEAR(opening->ceiling_m, 2.8, 0.15);
    EXPECT_GE(opening->air_top_m, 3.6);
    EXPECT_GE(opening->ceiling_columns, c.min_ceiling_columns);
  }
}

TEST(OverheadOpening, AClosedCeilingIsNone) {
  const Layer layer = deadEnd(true).layer();
  const TsdfVolumetricMap map(layer, TsdfVolumetricMap::Config{});
  EXPECT_FALSE(overheadOpening(Vec3d(2.0, 0.0, 0.6), map, OverheadOpeningConfig{}));
  EXPECT_FALSE(overheadOpening(Vec3d(3.5, -1.0, 0.6), map, OverheadOpeningConfig{}));
  // Inside rock, or in air the map has not observed: no column at all.
  EXPECT_FALSE(overheadOpening(Vec3d(8.0, 0.0, 0.6), map, OverheadOpeningConfig{}));
}

TEST(OverheadOpening, ACeilingNotObservedYetIsNone) {
  // Above the start the level LiDAR has not seen the ceiling: the air ends in unknown space
  // everywhere around, so nothing shows the ceiling the column would rise through.
  CorridorTsdfWorld w = deadEnd(true);
  w.observed_top_m = 1.8;
  const Layer layer = w.layer();
  const TsdfVolumetricMap map(layer, TsdfVolumetricMap::Config{});
  for (const Vec3d node : {Vec3d(6.0, 0.0, 0.6), Vec3d(2.0, 0.0, 0.6)}) {
    EXPECT_FALSE(overheadOpening(node, map, OverheadOpeningConfig{})) << node.transpose();
  }
}

TEST(OverheadOpening, AVaultLowerThanTheRiseIsNone) {
  // A junction's vault 0.3 m above its tunnels, closed and observed.
  const Layer layer = deadEnd(true, 3.1).layer();
  const TsdfVolumetricMap map(layer, TsdfVolumetricMap::Config{});
  EXPECT_FALSE(overheadOpening(Vec3d(6.0, 0.0, 0.6), map, OverheadOpeningConfig{}));
  OverheadOpeningConfig low;
  low.min_rise_m = 0.2;
  EXPECT_TRUE(overheadOpening(Vec3d(6.0, 0.0, 0.6), map, low));
}

TEST(OverheadOpening, DisabledOrBadConfig) {
  const Layer layer = deadEnd(true).layer();
  const TsdfVolumetricMap map(layer, TsdfVolumetricMap::Config{});
  OverheadOpeningConfig off;
  off.enabled = false;
  EXPECT_FALSE(overheadOpening(Vec3d(6.0, 0.0, 0.6), map, off));
  EXPECT_FALSE(overheadOpening(Vec3d(6.0, NAN, 0.6), map, OverheadOpeningConfig{}));
  OverheadOpeningConfig bad;
  bad.ring_outer_m = 1.0;
  EXPECT_THROW(bad.validate(), ConfigError);
  bad = OverheadOpeningConfig{};
  bad.min_ceiling_fraction = 0.0;
  EXPECT_THROW(bad.validate(), ConfigError);
  bad = OverheadOpeningConfig{};
  bad.ring_directions = 2;
  EXPECT_THROW(bad.validate(), ConfigError);
}

TEST(TsdfVolumetricMap, ColumnAboveIsTheObservedAirUpToItsCeiling) {
  const Layer layer = deadEnd(true).layer();
  const TsdfVolumetricMap map(layer, TsdfVolumetricMap::Config{});
  const auto closed = map.columnAbove(Vec3d(2.0, 0.0, 0.6), 10.0, 0.2);
  ASSERT_TRUE(closed);
  ASSERT_TRUE(closed->ceiling_m);
  EXPECT_NEAR(*closed->ceiling_m, 2.8, 0.11);
  EXPECT_NEAR(closed->free_top_m, 2.8, 0.11);
  const auto open = map.columnAbove(Vec3d(6.0, 0.0, 0.6), 10.0, 0.2);
  ASSERT_TRUE(open);
  EXPECT_FALSE(open->ceiling_m);  // ends in the shaft's unknown air
  EXPECT_NEAR(open->free_top_m, 3.8, 0.11);
  const auto capped = map.columnAbove(Vec3d(6.0, 0.0, 0.6), 2.0, 0.2);
  ASSERT_TRUE(capped);
  EXPECT_LE(capped->free_top_m, 2.11);
  EXPECT_FALSE(map.columnAbove(Vec3d(8.0, 0.0, 0.6), 10.0, 0.2));  // in rock
}

/// Plans from x = 1 in the dead end (all of it observed) for the detector's hysteresis cycles.
PlanResult planInDeadEnd(const CorridorTsdfWorld& w) {
  const Layer layer = w.layer();
  const TraversabilityGrid grid = w.grid(10.0, 0.1);
  const GridTerrainMap terrain(grid);
  HierarchicalPlannerConfig c;
  c.local_graph.collision_radius_m = 0.45;
  TsdfVolumetricMap::Config vc;
  vc.frustum.max_range_m = c.gain.sensor_range_m;
  const TsdfVolumetricMap volume(layer, vc);
  HierarchicalPlanner planner(c);
  PlanResult r;
  for (int k = 0; k < c.deployment.hysteresis_cycles + 1; ++k) {
    r = planner.plan(PlanarPose{Vec3d(1.0, 0.0, w.voxel_m + 0.6), 0.0}, &terrain, volume);
  }
  return r;
}

/// The candidate paths' ends, gains and confidences (for a failure's message).
std::string describe(const PlanResult& r) {
  std::ostringstream os;
  for (const auto& p : r.paths) {
    os << "\n  to (" << p.positions.back().transpose() << ") phi " << p.node_gain.back() << " Pi_C "
       << p.confidence.confidence
       << (p.overhead_barrier != EvaluatedPath::kNoNode ? " overhead" : "");
  }
  return os.str();
}

TEST(OverheadOpening, ThePlannerDeploysUnderAShaftAtADeadEnd) {
  const PlanResult r = planInDeadEnd(deadEnd(true));
  SCOPED_TRACE(describe(r));
  ASSERT_EQ(r.decision.decision, Decision::kDeploy) << r.decision.reason;
  ASSERT_LT(r.decision.path_index, r.paths.size());
  const EvaluatedPath& p = r.paths[r.decision.path_index];
  EXPECT_EQ(p.overhead_barrier, p.node_ids.size() - 1);
  ASSERT_TRUE(r.deployment);
  const Vec3d zone = p.positions[r.decision.barrier_index];
  EXPECT_LT(std::hypot(zone.x() - 6.0, zone.y()), 2.5) << zone.transpose();
  EXPECT_LE(zone.x(), 6.5 - 0.3);
}

TEST(OverheadOpening, ThePlannerDoesNotDeployUnderAClosedCeiling) {
  const PlanResult r = planInDeadEnd(deadEnd(false));
  EXPECT_NE(r.decision.decision, Decision::kDeploy) << r.decision.reason;
  for (const auto& p : r.paths) EXPECT_EQ(p.overhead_barrier, EvaluatedPath::kNoNode);
  HierarchicalPlannerConfig off;
  off.overhead.enabled = false;
  EXPECT_NO_THROW(off.validate());
}

}  // namespace
}  // namespace me
