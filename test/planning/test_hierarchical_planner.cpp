// The whole planning cycle on analytic corridor worlds: a T junction (two drivable branches, no
// deployment), a corridor blocked by stairs (deployment before them), aerial mode and caching.
#include "analytic_maps.h"
#include "marsupial_explorer/planning/hierarchical_planner.h"

#include <gtest/gtest.h>

#include <set>

namespace me {
namespace {

using test::Box2;
using test::CorridorWorld;

HierarchicalPlannerConfig groundConfig(std::uint32_t seed) {
  HierarchicalPlannerConfig c;
  c.local_graph.half_extent_xy_m = 9.0;
  c.local_graph.half_extent_z_m = 1.0;
  c.local_graph.max_nodes = 400;
  c.local_graph.seed = seed;
  c.gain.sensor_range_m = 6.0;
  c.gain.gain.phi_min = 0.65;
  c.deployment.phi_deploy = 0.65;
  c.deployment.hysteresis_cycles = 1;
  return c;
}

CorridorWorld junction() {
  CorridorWorld w;
  w.corridors = {Box2{-2, 6, -1.5, 1.5}, Box2{4.5, 7.5, -20, 20}};  // a T: branches along ±y
  return w;
}

TEST(HierarchicalPlanner, JunctionGivesAConfidentPathIntoEachBranchAndNoDeployment) {
  const CorridorWorld w = junction();
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    HierarchicalPlanner planner(groundConfig(seed));
    const PlanResult r = planner.plan(PlanarPose{Vec3d(0, 0, 0.1), 0.0}, &w, w);
    ASSERT_GT(r.frontier_count, 0u) << "seed " << seed;
    EXPECT_EQ(r.decision.decision, Decision::kExplore) << r.decision.reason;
    EXPECT_FALSE(r.deployment.has_value());
    bool up = false, down = false;
    for (const auto& p : r.paths) {
      if (p.confidence.penalized) continue;
      const Vec3d end = p.positions.back();
      up |= end.y() > 3.0;
      down |= end.y() < -3.0;
    }
    EXPECT_TRUE(up && down) << "seed " << seed << ": " << r.paths.size() << " candidate paths";
    // The hierarchy shrinks: G_C ⊂ G_PW ⊂ G_L (G_C adds evaluation nodes on long edges only).
    std::set<NodeId> pw_ids;
    for (const auto& n : r.pathways.nodes) pw_ids.insert(n.id);
    std::size_t from_pw = 0;
    for (const auto& n : r.candidate.nodes) from_pw += pw_ids.count(n.id);
    EXPECT_LT(from_pw, r.pathways.nodes.size());
    EXPECT_LT(r.pathways.nodes.size(), r.local.nodes.size());
    EXPECT_EQ(r.local.nodes.front().id, r.pathways.nodes.front().id);
  }
}

TEST(HierarchicalPlanner, StairsAcrossTheCorridorGiveADeploymentZoneBeforeThem) {
  CorridorWorld w;
  w.corridors = {Box2{-2, 20, -1.5, 1.5}};
  w.patches = {{Box2{4.0, 6.0, -1.5, 1.5}, 0.0f, 0.9f}};  // steep stairs: T^g = 0
  int deployments = 0;
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    HierarchicalPlanner planner(groundConfig(seed));
    const PlanResult r = planner.plan(PlanarPose{Vec3d(0, 0, 0.1), 0.0}, &w, w);
    for (const auto& p : r.paths) {
      if (p.positions.back().x() > 6.5) EXPECT_TRUE(p.confidence.penalized);
    }
    if (r.decision.decision != Decision::kDeploy) continue;
    ++deployments;
    ASSERT_TRUE(r.deployment.has_value());
    // The zone is the last confident node before the stairs, within 2 m of their foot (x = 4).
    EXPECT_LT(r.deployment->position.x(), 4.0 + 0.5 * 0.99);
    EXPECT_GT(r.deployment->position.x(), 2.0);
    EXPECT_FALSE(r.deployment->frontier_ids.empty());
    EXPECT_NE(r.deployment->reason.find("penalized"), std::string::npos);
  }
  EXPECT_GE(deployments, 4);
}

TEST(HierarchicalPlanner, WaterRouteLosesToTheDryRouteOfEqualLength) {
  CorridorWorld w = junction();
  w.patches = {{Box2{4.5, 7.5, 1.5, 20}, 1.0f, 0.15f}};  // the +y branch is flooded
  HierarchicalPlanner planner(groundConfig(3));
  const PlanResult r = planner.plan(PlanarPose{Vec3d(0, 0, 0.1), 0.0}, &w, w);
  ASSERT_EQ(r.decision.decision, Decision::kExplore) << r.decision.reason;
  EXPECT_LT(r.paths[r.decision.path_index].positions.back().y(), 1.5);  // not into the water
  double best_dry = 0.0, best_wet = 0.0;
  for (const auto& p : r.paths) {
    const double y = p.positions.back().y();
    if (y < -3.0) best_dry = std::max(best_dry, p.confidence.confidence);
    if (y > 3.0) best_wet = std::max(best_wet, p.confidence.confidence);
  }
  EXPECT_GT(best_dry, 0.9);
  EXPECT_LT(best_wet, best_dry);
}

// A robot that stands closer to the wall than the collision radius (its controller cut a corner)
// still gets edges out of its tight spot, so it is not stuck for good.
TEST(HierarchicalPlanner, ARobotCloserToTheWallThanTheRadiusCanStillLeave) {
  CorridorWorld w;
  w.corridors = {Box2{-2, 20, -1.5, 1.5}};
  HierarchicalPlannerConfig c = groundConfig(5);
  c.local_graph.collision_radius_m = 0.45;
  const PlanarPose tight{Vec3d(0, 1.2, 0.1), 0.0};  // 0.3 m from the wall at y = 1.5
  ASSERT_FALSE(w.isSegmentFree(Vec3d(0, 1.2, 0.7), Vec3d(0, 1.2, 0.7), 0.45));
  HierarchicalPlanner planner(c);
  const PlanResult r = planner.plan(tight, &w, w);
  ASSERT_EQ(r.decision.decision, Decision::kExplore) << r.decision.reason;
  const auto& path = r.paths[r.decision.path_index].positions;
  ASSERT_GE(path.size(), 2u);
  EXPECT_GT(path.back().x(), 2.0);  // down the corridor
  // Beyond its first radius the way out keeps the full radius.
  for (std::size_t k = 1; k < path.size(); ++k) {
    if ((path[k - 1] - path[0]).norm() < 0.45) continue;  // within the first radius
    EXPECT_TRUE(w.isSegmentFree(path[k - 1], path[k], 0.45)) << k;
  }
}

// A keep-out (StallMonitor) across the middle of a corridor: the next plans go round it, and a
// kept global frontier inside one is dropped.
TEST(HierarchicalPlanner, PlansGoRoundAKeepOut) {
  CorridorWorld w;
  w.corridors = {Box2{-2, 20, -1.5, 1.5}};
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    HierarchicalPlannerConfig c = groundConfig(seed);
    c.global_graph.link_radius_m = 20.0;  // keep the far frontiers of this one cycle
    HierarchicalPlanner planner(c);
    const PlanarPose robot{Vec3d(0, 0, 0.1), 0.0};
    planner.plan(robot, &w, w);
    ASSERT_FALSE(planner.globalGraph().frontiers().empty());
    KeepOut ahead;
    ahead.center_W = Vec3d(1.5, 0.0, 0.7);
    ahead.radius_m = 0.6;
    planner.addKeepOut(ahead);
    KeepOut on_frontier;
    on_frontier.center_W = planner.globalGraph().frontiers().front().position;
    on_frontier.radius_m = 0.2;
    planner.addKeepOut(on_frontier);
    ASSERT_EQ(planner.keepOuts().size(), 2u);

    const PlanResult r = planner.plan(robot, &w, w);
    ASSERT_EQ(r.decision.decision, Decision::kExplore) << r.decision.reason;
    for (const auto& n : r.local.nodes) {
      EXPECT_FALSE(ahead.contains(n.position)) << n.position.transpose();
    }
    const auto& path = r.paths[r.decision.path_index].positions;
    EXPECT_GT(path.back().x(), 3.0);  // still down the corridor, round the keep-out
    for (std::size_t k = 1; k < path.size(); ++k) {
      EXPECT_FALSE(ahead.intersects(path[k - 1], path[k])) << "seed " << seed << " edge " << k;
    }
    for (const auto& f : planner.globalGraph().frontiers()) {
      EXPECT_FALSE(on_frontier.contains(f.position)) << f.position.transpose();
    }
  }
  // At most kMaxKeepOuts are kept, the oldest dropped.
  HierarchicalPlanner planner(groundConfig(1));
  for (std::size_t i = 0; i < HierarchicalPlanner::kMaxKeepOuts + 5; ++i) {
    KeepOut k;
    k.center_W = Vec3d(static_cast<double>(i), 0, 0);
    planner.addKeepOut(k);
  }
  ASSERT_EQ(planner.keepOuts().size(), HierarchicalPlanner::kMaxKeepOuts);
  EXPECT_EQ(planner.keepOuts().front().center_W.x(), 5.0);
}

TEST(HierarchicalPlanner, AerialModeNeedsNoTerrainAndNeverDeploys) {
  CorridorWorld w = junction();
  auto c = groundConfig(2);
  c.mode = PlannerMode::kAerial;
  c.local_graph.half_extent_z_m = 1.5;
  HierarchicalPlanner planner(c);
  const PlanResult r = planner.plan(PlanarPose{Vec3d(0, 0, 1.5), 0.0}, nullptr, w);
  EXPECT_EQ(r.decision.decision, Decision::kExplore) << r.decision.reason;
  EXPECT_FALSE(r.deployment.has_value());
  for (const auto& n : r.local.nodes) EXPECT_TRUE(w.isFree(n.position, 0.29));
}

TEST(HierarchicalPlanner, GainsOfUnchangedFrustumsAreCached) {
  CorridorWorld w = junction();
  HierarchicalPlanner planner(groundConfig(4));
  planner.plan(PlanarPose{Vec3d(0, 0, 0.1), 0.0}, &w, w);
  const std::size_t first_calls = w.frustum_calls;
  planner.plan(PlanarPose{Vec3d(0, 0, 0.1), 0.0}, &w, w);
  EXPECT_GT(planner.gainEvaluator().cacheHits(), 0u);
  EXPECT_LT(w.frustum_calls - first_calls, first_calls);
  w.revision_value = 1;  // the map changed: every gain is evaluated again
  const std::uint64_t misses = planner.gainEvaluator().cacheMisses();
  const PlanResult r = planner.plan(PlanarPose{Vec3d(0, 0, 0.1), 0.0}, &w, w);
  EXPECT_GE(planner.gainEvaluator().cacheMisses() - misses, r.local.nodes.size() / 2);
}

}  // namespace
}  // namespace me
