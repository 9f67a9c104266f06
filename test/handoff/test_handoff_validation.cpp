// Handoff validation (each malformed kind refused with its reason), idempotent registry, frames.
#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/handoff/graph_transform.h"
#include "marsupial_explorer/handoff/handoff_registry.h"
#include "marsupial_explorer/handoff/handoff_validation.h"

#include <gtest/gtest.h>

namespace me {
namespace {

HandoffRequest validRequest(std::uint64_t id = 7) {
  HandoffRequest r;
  r.id = HandoffId(id);
  r.graph.header = {"map", 10};
  r.graph.level = GraphLevel::kUnified;
  for (int i = 0; i < 5; ++i) {
    GraphNode n;
    n.id = NodeId(100 + i);
    n.position = Vec3d(i, 0.5 * i, 0.6);
    n.is_frontier = i == 4;
    r.graph.nodes.push_back(n);
    if (i > 0) r.graph.edges.push_back({NodeId(99 + i), NodeId(100 + i), 1.1f});
  }
  r.deployment.header = {"map", 10};
  r.deployment.position = Vec3d(2, 1, 0.6);
  r.deployment.frontier_ids = {NodeId(104)};
  return r;
}

std::string reason(const HandoffRequest& r, const HandoffLimits& limits = HandoffLimits{}) {
  const auto v = validateHandoff(r, limits);
  return v.ok ? "" : v.reason;
}

TEST(HandoffValidation, AcceptsAValidGraph) { EXPECT_EQ(reason(validRequest()), ""); }

TEST(HandoffValidation, RefusesEachMalformedKindWithItsReason) {
  auto r = validRequest();
  r.graph.nodes[2].id = NodeId(101);
  EXPECT_NE(reason(r).find("node id 101 is not unique"), std::string::npos) << reason(r);
  r = validRequest();
  r.graph.edges.push_back({NodeId(100), NodeId(999), 1.0f});
  EXPECT_NE(reason(r).find("edge 100-999 names a node that does not exist"), std::string::npos);
  r = validRequest();
  r.graph.nodes[1].position.y() = std::nan("");
  EXPECT_NE(reason(r).find("node 101 has a non-finite pose"), std::string::npos);
  r = validRequest();
  r.graph.nodes[3].position.x() = 1e7;
  EXPECT_NE(reason(r).find("node 103 lies beyond"), std::string::npos);
  r = validRequest();
  HandoffLimits small;
  small.max_nodes = 3;
  EXPECT_NE(reason(r, small).find("5 nodes, more than the limit 3"), std::string::npos);
  small = HandoffLimits{};
  small.max_edges = 2;
  EXPECT_NE(reason(r, small).find("4 edges, more than the limit 2"), std::string::npos);
  r = validRequest();
  r.graph.header.frame_id = "ground/odom";
  EXPECT_NE(reason(r).find("graph frame 'ground/odom' is not a known frame"), std::string::npos);
  r = validRequest();
  r.deployment.header.frame_id = "elsewhere";
  EXPECT_NE(reason(r).find("deployment frame 'elsewhere'"), std::string::npos);
  r = validRequest();
  r.graph.level = GraphLevel::kLocal;
  EXPECT_NE(reason(r).find("not UNIFIED"), std::string::npos);
  r = validRequest();
  r.graph.nodes[4].is_frontier = false;
  r.deployment.frontier_ids.clear();
  EXPECT_NE(reason(r).find("no frontier"), std::string::npos);
  r = validRequest();
  r.deployment.frontier_ids = {NodeId(102)};
  EXPECT_NE(reason(r).find("deployment frontier 102 is not a frontier node"), std::string::npos);
  r = validRequest();
  r.graph.edges[0].length_m = -1.0f;
  EXPECT_NE(reason(r).find("invalid length"), std::string::npos);
  r = validRequest();
  r.graph.edges.push_back({NodeId(102), NodeId(102), 0.0f});
  EXPECT_NE(reason(r).find("self loop"), std::string::npos);
  r = validRequest();
  r.graph.nodes.clear();
  r.graph.edges.clear();
  EXPECT_NE(reason(r).find("no nodes"), std::string::npos);
}

TEST(HandoffValidation, RefusesDuplicateEdgesInEitherDirection) {
  auto r = validRequest();
  r.graph.edges.push_back({NodeId(101), NodeId(102), 2.0f});  // 101-102 again
  EXPECT_NE(reason(r).find("edge 101-102 is a duplicate"), std::string::npos) << reason(r);
  r = validRequest();
  r.graph.edges.push_back({NodeId(103), NodeId(102), 1.1f});  // 102-103 reversed
  EXPECT_NE(reason(r).find("edge 103-102 is a duplicate"), std::string::npos) << reason(r);
  r = validRequest();
  r.graph.edges.push_back({NodeId(100), NodeId(104), 4.5f});  // a new pair is fine
  EXPECT_EQ(reason(r), "");
}

TEST(HandoffValidation, RefusesAZeroNonFiniteOrNonUnitZoneOrientation) {
  auto r = validRequest();
  r.deployment.orientation = Quatd(0, 0, 0, 0);
  EXPECT_NE(reason(r).find("zero quaternion"), std::string::npos) << reason(r);
  r.deployment.orientation = Quatd(std::nan(""), 0, 0, 1);
  EXPECT_NE(reason(r).find("orientation is not finite"), std::string::npos) << reason(r);
  r.deployment.orientation = Quatd(2, 0, 0, 0);
  EXPECT_NE(reason(r).find("not a unit quaternion"), std::string::npos) << reason(r);
  r.deployment.orientation = Quatd(Eigen::AngleAxisd(0.7, Vec3d::UnitZ()));
  EXPECT_EQ(reason(r), "");
}

TEST(HandoffRegistry, RepeatedIdIsAcknowledgedOnceAndAppliedOnce) {
  int applied = 0;
  HandoffRegistry registry(HandoffLimits{}, [&](const HandoffRequest& r) {
    ++applied;
    return static_cast<std::uint32_t>(r.deployment.frontier_ids.size());
  });
  const auto first = registry.handle(validRequest(7));
  EXPECT_TRUE(first.accepted);
  EXPECT_EQ(first.frontiers_accepted, 1u);
  const auto again = registry.handle(validRequest(7));
  EXPECT_TRUE(again.accepted);
  EXPECT_EQ(again.message, first.message);
  EXPECT_EQ(applied, 1);
  EXPECT_EQ(registry.repeatedCount(), 1u);
  auto bad = validRequest(8);
  bad.graph.nodes[0].position.z() = std::nan("");
  const auto refused = registry.handle(bad);
  EXPECT_FALSE(refused.accepted);
  EXPECT_NE(refused.message.find("refused: node 100 has a non-finite pose"), std::string::npos);
  EXPECT_FALSE(registry.handle(validRequest(8)).accepted);  // id 8 already answered
  EXPECT_EQ(applied, 1);
  EXPECT_TRUE(registry.handle(validRequest(9)).accepted);
  EXPECT_EQ(applied, 2);
}

TEST(GraphTransform, MovesNodesAndZoneIntoTheNewFrame) {
  const auto r = validRequest();
  const Transform T = makeTransformXyzYaw(10, -2, 0.5, M_PI / 2);
  const auto g = transformGraph(r.graph, T, "aerial/odom");
  EXPECT_EQ(g.header.frame_id, "aerial/odom");
  EXPECT_TRUE(g.nodes[2].position.isApprox(T * r.graph.nodes[2].position));
  EXPECT_NEAR(g.nodes[2].yaw, M_PI / 2, 1e-12);
  EXPECT_EQ(g.edges.size(), r.graph.edges.size());
  const auto z = transformZone(r.deployment, T, "aerial/odom");
  EXPECT_TRUE(z.position.isApprox(T * r.deployment.position));
  EXPECT_NEAR(yawOf(Transform(z.orientation.toRotationMatrix())), M_PI / 2, 1e-12);
}

}  // namespace
}  // namespace me
