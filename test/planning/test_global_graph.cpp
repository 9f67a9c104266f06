// Global frontiers across cycles, repositioning paths, and the unified graph for the handoff.
#include "analytic_maps.h"
#include "marsupial_explorer/planning/global_graph.h"
#include "marsupial_explorer/planning/hierarchical_planner.h"
#include "marsupial_explorer/planning/unified_graph.h"

#include <gtest/gtest.h>

#include <algorithm>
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

TEST(GlobalGraph, TheWayToTheTrajectoryIsOneTheJoinRuleAdmits) {
  // A drone's trajectory up a shaft (x = 0) and across a loft (z = 6); it hovers in the loft at
  // (1, 0, 5.6), beside the shaft's mouth: the nearest trajectory node is down the shaft past the
  // rim (no straight way), the loft's are a free way back.
  GlobalGraph g(GlobalGraphConfig{});
  std::uint64_t next = 1;
  for (int z = 0; z <= 6; ++z) g.addRobotPosition(Vec3d(0, 0, z), &next);
  for (int x = 1; x <= 3; ++x) g.addRobotPosition(Vec3d(x, 0, 6), &next);
  g.addFrontiers({frontier(100, Vec3d(0, 1, 0), 0.9f)});  // at the shaft's foot
  const Vec3d hover(1.0, 0.0, 5.6);
  const GlobalGraph::JoinRule loft_only = [](const Vec3d&, const Vec3d& to) {
    return to.z() > 5.5;
  };
  const auto checked = g.repositioningPath(hover, 0.01, nullptr, {}, loft_only);
  ASSERT_TRUE(checked.has_value());
  ASSERT_GE(checked->size(), 2u);
  EXPECT_GT((*checked)[1].z(), 5.5);  // first to the loft's trajectory, then down the shaft
  EXPECT_TRUE(checked->back().isApprox(Vec3d(0, 1, 0)));
  const auto unchecked = g.repositioningPath(hover, 0.01);
  ASSERT_TRUE(unchecked.has_value());
  EXPECT_LT((*unchecked)[1].z(), 5.5);  // straight down past the rim
  // A rule that admits nothing leaves the old joins (the robot is not frozen in place).
  const auto none = g.repositioningPath(hover, 0.01, nullptr, {},
                                        [](const Vec3d&, const Vec3d&) { return false; });
  ASSERT_TRUE(none.has_value());
  EXPECT_EQ(*none, *unchecked);
}

GraphNode routeNode(std::uint64_t id, const Vec3d& p) {
  GraphNode n;
  n.id = NodeId(id);
  n.position = p;
  return n;
}

// Held-out world_gen world 2001: the frontiers at the foot of the stairs, seen 7-9 m from the
// junction the robot drove through, were dropped (no trajectory node within link_radius_m); the
// robot explored a dead-end branch and stopped as "complete". A frontier keeps the local graph's
// route to it, and the repositioning path follows that route.
TEST(GlobalGraph, AFrontierSeenFarDownATunnelIsReachedByItsRoute) {
  GlobalGraph g(GlobalGraphConfig{});
  std::uint64_t next = 1;
  for (int x = 0; x <= 3; ++x) g.addRobotPosition(Vec3d(x, 0, 0), &next);
  // From (3, 0) the local graph reaches a frontier 12 m up a tunnel along +y.
  std::vector<GraphNode> route;
  for (int y = 0; y < 12; y += 2) route.push_back(routeNode(500 + y, Vec3d(3, y, 0)));
  // A second frontier of the same cycle shares the route's first nodes (the same ids).
  std::vector<GraphNode> side(route.begin(), route.begin() + 3);
  side.push_back(routeNode(600, Vec3d(5, 4, 0)));
  g.addFrontiers({frontier(100, Vec3d(3, 12, 0), 0.9f), frontier(101, Vec3d(7, 4, 0), 0.8f),
                  frontier(102, Vec3d(3, -12, 0), 0.95f)},
                 {route, side, {}});
  // 102 has no route and is far from the trajectory: no known way to it.
  ASSERT_EQ(g.frontiers().size(), 2u);
  EXPECT_EQ(g.frontiers()[0].id, NodeId(100));
  const IndexedGraph graph = g.graph();
  EXPECT_EQ(graph.nodes.size(), 4u + 6u + 1u + 2u);  // shared route nodes once
  // The robot drove on, away along -x; the way back to 100 is along the trajectory, then the route.
  for (int x = 3; x >= -10; --x) g.addRobotPosition(Vec3d(x, -0.5, 0), &next);
  std::vector<NodeId> ids;
  const auto path = g.repositioningPath(Vec3d(-10, -0.5, 0), 0.001, &ids);
  ASSERT_TRUE(path.has_value());
  EXPECT_TRUE(path->back().isApprox(Vec3d(3, 12, 0)));
  EXPECT_EQ(ids.back(), NodeId(100));
  for (int y = 2; y < 12; y += 2) {
    EXPECT_NE(std::find(ids.begin(), ids.end(), NodeId(500 + y)), ids.end()) << "route node " << y;
  }
  for (std::size_t k = 1; k < path->size(); ++k) {
    EXPECT_LE(((*path)[k] - (*path)[k - 1]).norm(), 2.5) << "a step off the route at " << k;
  }
  // Re-found with a higher gain from elsewhere, the frontier takes the new route.
  g.addFrontiers({frontier(103, Vec3d(3.5, 12, 0), 0.99f)},
                 {{routeNode(700, Vec3d(-10, -0.5, 0)), routeNode(701, Vec3d(-3, 12, 0))}});
  ASSERT_EQ(g.frontiers().size(), 2u);
  EXPECT_EQ(g.frontiers()[0].id, NodeId(103));
  const auto again = g.repositioningPath(Vec3d(-10, -0.5, 0), 0.001, &ids);
  ASSERT_TRUE(again.has_value());
  EXPECT_NE(std::find(ids.begin(), ids.end(), NodeId(701)), ids.end());
}

// In the planner: a frontier at the edge of the local box, farther than link_radius_m from the
// only trajectory node, is kept as a global frontier.
TEST(GlobalGraph, ThePlannerKeepsFrontiersFarFromTheTrajectory) {
  test::CorridorWorld w;
  w.corridors = {test::Box2{-2, 30, -1.5, 1.5}};
  HierarchicalPlannerConfig c;
  c.local_graph.half_extent_xy_m = 10.0;
  c.local_graph.half_extent_z_m = 1.0;
  c.local_graph.max_nodes = 300;
  c.gain.sensor_range_m = 6.0;
  HierarchicalPlanner planner(c);
  planner.plan(PlanarPose{Vec3d(0, 0, 0.1), 0.0}, &w, w);
  double farthest = 0.0;
  for (const auto& f : planner.globalGraph().frontiers())
    farthest = std::max(farthest, f.position.x());
  EXPECT_GT(farthest, c.global_graph.link_radius_m + 1.0);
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
