// Global frontiers across cycles, repositioning paths, and the unified graph for the handoff.
#include "analytic_maps.h"
#include "marsupial_explorer/planning/global_graph.h"
#include "marsupial_explorer/planning/hierarchical_planner.h"
#include "marsupial_explorer/planning/unified_graph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <queue>
#include <unordered_map>
#include <unordered_set>

namespace me {
namespace {

GraphNode frontier(std::uint64_t id, const Vec3d& p, float gain) {
  GraphNode n;
  n.id = NodeId(id);
  n.position = p;
  n.volumetric_gain = gain;
  n.is_frontier = true;
  return n;
}

bool connected(const NavigationGraph& g) {
  std::unordered_map<NodeId, std::vector<NodeId>> adj;
  for (const auto& e : g.edges) {
    adj[e.from].push_back(e.to);
    adj[e.to].push_back(e.from);
  }
  std::unordered_set<NodeId> seen{g.nodes.front().id};
  std::queue<NodeId> q;
  q.push(g.nodes.front().id);
  while (!q.empty()) {
    for (NodeId n : adj[q.front()])
      if (seen.insert(n).second) q.push(n);
    q.pop();
  }
  return seen.size() == g.nodes.size();
}

TEST(GlobalGraph, KeepsMergesAndDropsFrontiers) {
  GlobalGraphConfig c;
  c.phi_min = 0.5;
  GlobalGraph g(c);
  std::uint64_t next = 1000;
  for (int x = 0; x <= 10; ++x) g.addRobotPosition(Vec3d(x * 0.5, 0, 0), &next);
  EXPECT_EQ(g.trajectory().size(), 6u);  // every 1 m
  g.addFrontiers({frontier(1, Vec3d(2, 2, 0), 0.8f), frontier(2, Vec3d(2.5, 2, 0), 0.9f),
                  frontier(3, Vec3d(5, -2, 0), 0.7f), frontier(4, Vec3d(30, 0, 0), 0.9f)});
  ASSERT_EQ(g.frontiers().size(), 2u);  // 1 and 2 merged (the higher gain kept), 4 unreachable
  EXPECT_EQ(g.frontiers()[0].id, NodeId(2));
  const std::size_t dropped =
      g.revalidate([](const GraphNode& n) { return n.position.y() > 0 ? 0.2 : 0.75; });
  EXPECT_EQ(dropped, 1u);
  ASSERT_EQ(g.frontiers().size(), 1u);
  EXPECT_EQ(g.frontiers()[0].id, NodeId(3));
}

TEST(GlobalGraph, RepositioningPathFollowsTheTrajectoryToTheBestFrontier) {
  GlobalGraph g(GlobalGraphConfig{});
  std::uint64_t next = 1;
  for (int x = 0; x <= 10; ++x) g.addRobotPosition(Vec3d(x, 0, 0), &next);
  g.addFrontiers({frontier(100, Vec3d(1, 2, 0), 0.7f), frontier(101, Vec3d(9, 2, 0), 0.95f)});
  std::vector<NodeId> ids;
  const auto path = g.repositioningPath(Vec3d(10, 0.2, 0), 0.01, &ids);
  ASSERT_TRUE(path.has_value());
  EXPECT_TRUE(path->back().isApprox(Vec3d(9, 2, 0)));
  EXPECT_EQ(ids.back(), NodeId(101));
  // With a strong length penalty the far, better frontier loses to the near one.
  const auto near = g.repositioningPath(Vec3d(0, 0, 0), 0.1, &ids);
  ASSERT_TRUE(near.has_value());
  EXPECT_EQ(ids.back(), NodeId(100));
  EXPECT_FALSE(GlobalGraph(GlobalGraphConfig{}).repositioningPath(Vec3d::Zero(), 0.1));
}

TEST(UnifiedGraph, IsWellFormedConnectedAndHoldsPathAndGlobalFrontiers) {
  // A corridor along x blocked by stairs at x = 4..6, and a side passage along -y explored
  // first: its frontiers become global frontiers, out of the local box when the robot reaches
  // the stairs.
  test::CorridorWorld w;
  w.corridors = {test::Box2{-2, 20, -1.5, 1.5}, test::Box2{-1, 1, -14, 1.5}};
  w.patches = {{test::Box2{4.0, 6.0, -1.5, 1.5}, 0.0f, 0.9f}};
  HierarchicalPlannerConfig c;
  c.local_graph.half_extent_xy_m = 6.0;
  c.local_graph.half_extent_z_m = 1.0;
  c.local_graph.max_nodes = 300;
  c.gain.sensor_range_m = 6.0;
  c.gain.gain.phi_min = 0.65;
  c.global_graph.phi_min = 0.65;
  c.deployment.phi_deploy = 0.65;
  c.deployment.hysteresis_cycles = 1;
  HierarchicalPlanner planner(c);
  planner.plan(PlanarPose{Vec3d(0, -5, 0.1), -M_PI / 2}, &w, w);
  ASSERT_FALSE(planner.globalGraph().frontiers().empty());
  const PlanResult r = planner.plan(PlanarPose{Vec3d(2, 0, 0.1), 0.0}, &w, w);
  ASSERT_EQ(r.decision.decision, Decision::kDeploy) << r.decision.reason;
  const Header h{"map", 42};
  const auto unified = planner.unifiedGraph(r, h);
  ASSERT_TRUE(unified.has_value());
  EXPECT_EQ(unified->level, GraphLevel::kUnified);
  EXPECT_EQ(unified->header.frame_id, "map");
  const GraphSummary s = summarizeGraph(*unified);
  EXPECT_TRUE(s.wellFormed()) << s.describe(unified->level);
  EXPECT_TRUE(connected(*unified));
  // Every frontier beyond the barrier and every kept global frontier is in the graph.
  std::unordered_set<NodeId> ids;
  for (const auto& n : unified->nodes) ids.insert(n.id);
  for (NodeId f : r.deployment->frontier_ids) EXPECT_TRUE(ids.count(f));
  for (const auto& f : planner.globalGraph().frontiers()) EXPECT_TRUE(ids.count(f.id));
  EXPECT_GT(s.frontiers, r.deployment->frontier_ids.size());  // global ones too
}

TEST(UnifiedGraph, APairInBothThePathAndTheGlobalGraphIsOneEdge) {
  GlobalGraph global(GlobalGraphConfig{});
  std::uint64_t next = 1;
  for (int x = 0; x <= 3; ++x) global.addRobotPosition(Vec3d(x, 0, 0), &next);
  ASSERT_GE(global.trajectory().size(), 3u);
  const auto& t = global.trajectory();
  EvaluatedPath path;  // back along the trajectory: its edges are the global graph's too
  for (std::size_t k : {std::size_t{2}, std::size_t{1}, std::size_t{0}}) {
    path.node_ids.push_back(t[k].id);
    path.positions.push_back(t[k].position);
  }
  const NavigationGraph g = buildUnifiedGraph(path, global, Header{"map", 1});
  const GraphSummary s = summarizeGraph(g);
  EXPECT_EQ(s.duplicate_edges, 0u) << s.describe(g.level);
  EXPECT_TRUE(s.wellFormed()) << s.describe(g.level);
  EXPECT_TRUE(connected(g));
}

TEST(GlobalGraph, SeedFromAUnifiedGraphKeepsItsReachableFrontiers) {
  NavigationGraph unified;
  unified.level = GraphLevel::kUnified;
  for (int i = 0; i < 5; ++i) {
    GraphNode n;
    n.id = NodeId(100 + i);
    n.position = Vec3d(i, 0, 0.6);
    unified.nodes.push_back(n);
  }
  unified.nodes.push_back(frontier(200, Vec3d(6.0, 0.5, 1.0), 1.2f));   // near the path
  unified.nodes.push_back(frontier(201, Vec3d(40.0, 0.0, 1.0), 1.5f));  // linked to nothing
  GraphNode bad = frontier(202, Vec3d(std::nan(""), 0, 0), 2.0f);
  unified.nodes.push_back(bad);
  GlobalGraph g(GlobalGraphConfig{});
  EXPECT_EQ(g.seed(unified), 1u);
  ASSERT_EQ(g.frontiers().size(), 1u);
  EXPECT_EQ(g.frontiers()[0].id, NodeId(200));
  EXPECT_EQ(g.trajectory().size(), 5u);
  const auto path = g.repositioningPath(Vec3d(0, 0, 0.6), 0.01);
  ASSERT_TRUE(path.has_value());
  EXPECT_TRUE(path->back().isApprox(Vec3d(6.0, 0.5, 1.0)));
}

}  // namespace
}  // namespace me
