#include "marsupial_explorer/common/colormap.h"
#include "marsupial_explorer/common/navigation_graph.h"
#include "marsupial_explorer/common/terrain_class.h"
#include "marsupial_explorer/common/traversability_grid.h"

#include <gtest/gtest.h>

namespace me {
namespace {

NavigationGraph chain(int n) {
  NavigationGraph g;
  for (int i = 0; i < n; ++i) {
    GraphNode node;
    node.id = NodeId(100 + i);
    node.position = Vec3d(i, 0, 0);
    node.is_frontier = (i == n - 1);
    g.nodes.push_back(node);
    if (i > 0) g.edges.push_back({NodeId(99 + i), NodeId(100 + i), 1.0f});
  }
  return g;
}

TEST(GraphSummary, CountsAWellFormedGraph) {
  const auto s = summarizeGraph(chain(5));
  EXPECT_EQ(s.nodes, 5u);
  EXPECT_EQ(s.edges, 4u);
  EXPECT_EQ(s.frontiers, 1u);
  EXPECT_TRUE(s.wellFormed());
  EXPECT_EQ(s.describe(GraphLevel::kUnified),
            "level UNIFIED: 5 nodes (1 frontiers), 4 edges, well formed");
}

TEST(GraphSummary, FindsEachFault) {
  auto g = chain(4);
  g.nodes.push_back(g.nodes[0]);                         // duplicate id
  g.nodes[1].position.y() = std::nan("");                // non-finite
  g.edges.push_back({NodeId(100), NodeId(555), 1.0f});   // dangling
  g.edges.push_back({NodeId(101), NodeId(101), 0.0f});   // self loop
  g.edges.push_back({NodeId(100), NodeId(102), -1.0f});  // bad length
  g.edges.push_back({NodeId(102), NodeId(101), 1.0f});   // 101-102 again, reversed
  const auto s = summarizeGraph(g);
  EXPECT_EQ(s.duplicate_ids, 1u);
  EXPECT_EQ(s.non_finite_nodes, 1u);
  EXPECT_EQ(s.dangling_edges, 1u);
  EXPECT_EQ(s.self_loops, 1u);
  EXPECT_EQ(s.bad_lengths, 1u);
  EXPECT_EQ(s.duplicate_edges, 1u);
  EXPECT_FALSE(s.wellFormed());
  EXPECT_NE(s.describe(GraphLevel::kLocal).find("1 dangling edges"), std::string::npos);
  EXPECT_NE(s.describe(GraphLevel::kLocal).find("1 duplicate edges"), std::string::npos);
  EXPECT_EQ(undirectedEdgeKey(NodeId(7), NodeId(3)), undirectedEdgeKey(NodeId(3), NodeId(7)));
}

TEST(TraversabilityGrid, ValidateReportsLayerMismatch) {
  TraversabilityGrid g;
  g.geometry = GridGeometry{Vec2d(0, 0), 0.1, 3, 2};
  g.allocate();
  EXPECT_EQ(g.validate(), "");
  EXPECT_TRUE(std::isnan(g.traversability[5]));
  g.risk.pop_back();
  EXPECT_NE(g.validate().find("layer risk has 5 values, expected 6"), std::string::npos);
  g.allocate();
  g.geometry.resolution_m = 0.0;
  EXPECT_NE(g.validate().find("resolution_m"), std::string::npos);
}

TEST(Colormap, EndsAndUnknown) {
  EXPECT_FLOAT_EQ(traversabilityColor(0.0f).r, 1.0f);
  EXPECT_FLOAT_EQ(traversabilityColor(0.0f).g, 0.0f);
  EXPECT_FLOAT_EQ(traversabilityColor(1.0f).g, 1.0f);
  EXPECT_FLOAT_EQ(traversabilityColor(1.0f).r, 0.0f);
  EXPECT_FLOAT_EQ(traversabilityColor(0.5f).r, 1.0f);
  EXPECT_FLOAT_EQ(traversabilityColor(0.5f).g, 1.0f);
  EXPECT_FLOAT_EQ(traversabilityColor(7.0f).g, 1.0f);
  EXPECT_FLOAT_EQ(traversabilityColor(std::nanf("")).r, 0.5f);
}

TEST(TerrainClass, NamesRoundTripAndEncodingIsFixed) {
  for (int i = 0; i < kNumTerrainClasses; ++i) {
    const auto c = static_cast<TerrainClass>(i);
    EXPECT_EQ(terrainClassFromName(terrainClassName(c)), c);
  }
  EXPECT_EQ(static_cast<int>(TerrainClass::kUndesirable), 1);
  EXPECT_EQ(static_cast<int>(TerrainClass::kOptimal), 3);
  EXPECT_FALSE(terrainClassFromName("lava").has_value());
}

}  // namespace
}  // namespace me
