// LocalGraphBuilder in aerial mode against an analytic shaft: a 4 m wide, 3 m tall tunnel with a
// shaft of 1.16 m radius (world_gen's shaft family, held-out seed 2078) rising from its roof to
// 9 m. Uniform samples fill the 20 x 20 x 12 m box by volume, so the shaft's free column (centres
// within 0.66 m of its axis) often has a gap wider than the edges reach; nodes along narrow
// passages (passage_width_m) chain it to its top.
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/planning/graph_search.h"
#include "marsupial_explorer/planning/local_graph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace me {
namespace {

class ShaftWorld : public VolumetricMap {
 public:
  Vec2d axis{5.0, 0.0};
  double shaft_radius_m = 1.16;
  double tunnel_half_width_m = 2.0, tunnel_height_m = 3.0, top_m = 9.0;

  bool isFree(const Vec3d& p, double r) const override {
    const bool in_tunnel = std::abs(p.x()) + r <= 10.0 &&
                           std::abs(p.y()) + r <= tunnel_half_width_m && p.z() - r >= 0.0 &&
                           p.z() + r <= tunnel_height_m;
    const bool in_shaft =
        (p.head<2>() - axis).norm() + r <= shaft_radius_m && p.z() - r >= 0.0 && p.z() + r <= top_m;
    return in_tunnel || in_shaft;
  }
  bool isSegmentFree(const Vec3d& a, const Vec3d& b, double r) const override {
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.05)));
    for (int i = 0; i <= n; ++i) {
      if (!isFree(a + (b - a) * (static_cast<double>(i) / n), r)) return false;
    }
    return true;
  }
  FrustumCounts frustumCounts(const Transform&) const override { return FrustumCounts{}; }
  FootprintStats semanticFootprint(const PlanarPose&, double, double) const override {
    return FootprintStats{};
  }
  std::uint64_t revision(const Vec3d&, double) const override { return 0; }
};

LocalGraphConfig aerialConfig(std::uint32_t seed) {
  LocalGraphConfig c;  // config/aerial/planner.yaml's local graph
  c.mode = PlannerMode::kAerial;
  c.half_extent_xy_m = 10.0;
  c.half_extent_z_m = 6.0;
  c.attempts_per_node = 12;
  c.max_nodes = 600;
  c.collision_radius_m = 0.5;
  c.seed = seed;
  return c;
}

/// The graph the builder samples around a drone in the tunnel, 2 m from the shaft's axis.
IndexedGraph buildAt(const LocalGraphConfig& c, const VolumetricMap& map) {
  LocalGraphBuilder builder(c);
  std::uint64_t next_id = 1;
  return builder.build(PlanarPose{Vec3d(3.0, 0.0, 1.5), 0.0}, nullptr, map, &next_id);
}

/// The height of the highest node the root reaches.
double highestReached(const IndexedGraph& g) {
  const ShortestPathTree tree = shortestPaths(g.graph, 0);
  double top = g.nodes[0].position.z();
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    if (tree.reachable(i)) top = std::max(top, g.nodes[i].position.z());
  }
  return top;
}

TEST(LocalGraphBuilder, NodesFollowANarrowShaftToItsTop) {
  const ShaftWorld shaft;
  constexpr int kSeeds = 20;
  int followed = 0, uniform = 0;
  for (std::uint32_t seed = 1; seed <= kSeeds; ++seed) {
    LocalGraphConfig c = aerialConfig(seed);
    c.passage_width_m = 2.0;  // config/aerial/planner.yaml
    const IndexedGraph g = buildAt(c, shaft);
    for (const GraphNode& n : g.nodes) EXPECT_TRUE(shaft.isFree(n.position, c.collision_radius_m));
    // 7 m: 4 m above the tunnel's roof, 1.5 m below the top of the box.
    followed += highestReached(g) >= 7.0;
    c.passage_width_m = 0.0;
    uniform += highestReached(buildAt(c, shaft)) >= 7.0;
  }
  EXPECT_EQ(followed, kSeeds);
  EXPECT_LT(uniform, kSeeds * 3 / 4);  // about half: 18 of 40 seeds in a probe of 1-40
}

TEST(LocalGraphBuilder, AWideTunnelIsNoPassage) {
  // The same tunnel without a shaft: the drone's centre crosses 3 m of it sideways and 2 m up,
  // so no node is added (and the first nodes are the same samples).
  ShaftWorld tunnel;
  tunnel.shaft_radius_m = 0.0;
  LocalGraphConfig c = aerialConfig(3);
  const IndexedGraph plain = buildAt(c, tunnel);
  c.passage_width_m = 2.0;
  const IndexedGraph followed = buildAt(c, tunnel);
  ASSERT_EQ(plain.nodes.size(), followed.nodes.size());
  for (std::size_t i = 0; i < plain.nodes.size(); ++i) {
    EXPECT_EQ(plain.nodes[i].position, followed.nodes[i].position);
  }
}

TEST(LocalGraphConfig, PassageWidthIsNotNegative) {
  LocalGraphConfig c;
  c.passage_width_m = -1.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c.passage_width_m = std::nan("");
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace me
