// The floor-level body check of ground edges (TerrainMap::floorObstructed): GridTerrainMap against
// a brute-force reading of a grid with a rock, and the planner's graphs keeping the clearance
// from a rock lower than the body capsule.
#include "analytic_maps.h"
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/segment_geometry.h"
#include "marsupial_explorer/planning/floor_along_path.h"
#include "marsupial_explorer/planning/floor_rise_index.h"
#include "marsupial_explorer/planning/grid_terrain_map.h"
#include "marsupial_explorer/planning/hierarchical_planner.h"

#include <gtest/gtest.h>
#include <iostream>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace me {
namespace {

using test::Box2;
using test::CorridorWorld;

// A level floor at z = 0 (T^g = 1) over [-3, 3)² at 0.1 m with a 0.3 m rock (T^g = 0) on the
// cells whose centres lie in [0.6, 1.0] × [-0.2, 0.2].
TraversabilityGrid rockGrid() {
  TraversabilityGrid g;
  g.header.frame_id = "map";
  g.geometry.origin_m = Vec2d(-3.0, -3.0);
  g.geometry.resolution_m = 0.1;
  g.geometry.size_x = g.geometry.size_y = 60;
  g.allocate();
  for (int iy = 0; iy < 60; ++iy) {
    for (int ix = 0; ix < 60; ++ix) {
      const Vec2d c = g.geometry.cellCenter(ix, iy);
      const bool rock = c.x() > 0.59 && c.x() < 1.01 && std::abs(c.y()) < 0.21;
      g.elevation[g.index(ix, iy)] = rock ? 0.3f : 0.0f;
      g.traversability[g.index(ix, iy)] = rock ? 0.0f : 1.0f;
    }
  }
  return g;
}

// Segments past the rock at random: obstructed exactly when a rock cell's centre is within the
// radius of the segment and the segment's nearest point to it is on drivable floor.
TEST(GridTerrainMap, FloorObstructedWhereTheSweptFootprintBrushesARock) {
  const TraversabilityGrid grid = rockGrid();
  const GridTerrainMap map(grid);
  const FloorClearance c;  // the defaults: 0.55 m, 0.25 m rise, T^g 0.5
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> xy(-2.0, 2.0);
  int obstructed = 0;
  for (int k = 0; k < 400; ++k) {
    const Vec2d a(xy(rng), xy(rng)), b(xy(rng), xy(rng));
    bool expected = false;
    for (int iy = 0; iy < 60; ++iy) {
      for (int ix = 0; ix < 60; ++ix) {
        if (grid.elevation[grid.index(ix, iy)] < 0.2f) continue;
        const Vec2d cell = grid.geometry.cellCenter(ix, iy);
        const Vec2d nearest = closestOnSegment(cell, a, b);
        const bool on_rock = nearest.x() >= 0.6 && nearest.x() < 1.0 && nearest.y() >= -0.2 &&
                             nearest.y() < 0.2;  // the cells of T^g = 0
        if ((cell - nearest).norm() <= c.radius_m && !on_rock) expected = true;
      }
    }
    const Vec3d a3(a.x(), a.y(), 0.0), b3(b.x(), b.y(), 0.0);
    ASSERT_EQ(map.floorObstructed(a3, b3, c, false), expected)
        << "segment " << k << ": " << a.transpose() << " -> " << b.transpose();
    obstructed += expected;
  }
  EXPECT_GT(obstructed, 40);  // the sample covers both answers
  EXPECT_LT(obstructed, 360);
}

// The index flags exactly the cells that rise enough above the lowest floor around them: the
// rock's, for a rise below its height; none for a rise above it.
TEST(FloorRiseIndex, FlagsTheCellsThatCanRiseAboveAnEdgesFloor) {
  const TraversabilityGrid g = rockGrid();
  const FloorRiseIndex index(g, 2, 0.5, 0.25);
  EXPECT_EQ(index.flaggedCount(), 16u);  // the 4 × 4 rock cells
  for (int iy = 0; iy < 60; ++iy) {
    for (int ix = 0; ix < 60; ++ix) {
      EXPECT_EQ(index.flagged(ix, iy), g.elevation[g.index(ix, iy)] > 0.2f) << ix << ", " << iy;
    }
  }
  EXPECT_TRUE(index.anyFlagged(0, 59, 0, 59));
  EXPECT_TRUE(index.anyFlagged(39, 39, 29, 29));   // the rock cell at (0.95, -0.05)
  EXPECT_FALSE(index.anyFlagged(40, 59, 0, 59));   // east of the rock
  EXPECT_FALSE(index.anyFlagged(36, 39, 32, 40));  // north of it
  EXPECT_EQ(FloorRiseIndex(g, 2, 0.5, 0.35).flaggedCount(), 0u);
}

TEST(GridTerrainMap, FloorRiseIsMeasuredFromTheFloorUnderTheEdge) {
  TraversabilityGrid g = rockGrid();
  // An unobserved pit over x in [-3, -1], y in [1, 3] with one known cell of a ledge inside it,
  // at (-2.45, 1.95), 0.6 m below the rim (1.35 m above the line into the pit there).
  for (int iy = 40; iy < 60; ++iy) {
    for (int ix = 0; ix < 20; ++ix) {
      g.elevation[g.index(ix, iy)] = kUnknownF;
      g.traversability[g.index(ix, iy)] = kUnknownF;
    }
  }
  g.elevation[g.index(5, 49)] = -0.6f;
  const GridTerrainMap map(g);
  FloorClearance c;
  c.radius_m = 0.5;
  // Beside the rock, 0.45 m from its outer cell centres: obstructed; 0.55 m: clear.
  EXPECT_TRUE(map.floorObstructed(Vec3d(0, 0.6, 0), Vec3d(2, 0.6, 0), c, false));
  EXPECT_FALSE(map.floorObstructed(Vec3d(0, 0.7, 0), Vec3d(2, 0.7, 0), c, false));
  // The floor under the edge is the reference, not the line between its ends: nodes 0.2 m up
  // do not hide the rock's 0.3 m.
  EXPECT_TRUE(map.floorObstructed(Vec3d(0, 0.6, 0.2), Vec3d(2, 0.6, 0.2), c, false));
  c.max_rise_m = 0.35;
  EXPECT_FALSE(map.floorObstructed(Vec3d(0, 0.6, 0), Vec3d(2, 0.6, 0), c, false));
  c.max_rise_m = 0.25;
  // Straight over the rock: its own floor is the barrier (T^g 0), judged by the confidence.
  EXPECT_FALSE(map.floorObstructed(Vec3d(0, 0, 0), Vec3d(2, 0, 0), c, false));
  // Down into the pit: the rim is not above the floor under the edge (the line a-b would put
  // it 0.9 m up at y = 0.9).
  EXPECT_FALSE(map.floorObstructed(Vec3d(-2, 0, 0), Vec3d(-2, 1.6, -1.6), c, false));
  // Over the unknown pit floor there is nothing to rise above: the ledge beside it is not
  // counted (the path's confidence judges unknown terrain).
  EXPECT_FALSE(map.floorObstructed(Vec3d(-2, 1.5, -1.5), Vec3d(-2, 2.4, -2.4), c, false));
  // Outside the grid nothing is known; a point segment is a disc.
  EXPECT_FALSE(map.floorObstructed(Vec3d(10, 10, 0), Vec3d(12, 10, 0), c, false));
  EXPECT_TRUE(map.floorObstructed(Vec3d(0.8, 0.6, 0), Vec3d(0.8, 0.6, 0), c, false));
}

// A robot standing 0.35 m from the rock may drive away from it or along it, not towards it.
TEST(GridTerrainMap, ARobotByARockMayLeaveItAtTheFloor) {
  const GridTerrainMap map(rockGrid());
  FloorClearance c;
  c.radius_m = 0.5;
  const Vec3d by_rock(0.8, 0.55, 0.0);
  EXPECT_FALSE(map.floorObstructed(by_rock, Vec3d(0.8, 2.0, 0), c, true));   // away
  EXPECT_FALSE(map.floorObstructed(by_rock, Vec3d(-1.5, 2.0, 0), c, true));  // away, sideways
  EXPECT_TRUE(map.floorObstructed(by_rock, Vec3d(2.0, 0.45, 0), c, true));   // closer
  EXPECT_TRUE(map.floorObstructed(by_rock, Vec3d(0.8, 2.0, 0), c, false));   // not the root
  // Leaving one rock does not excuse passing another further on.
  TraversabilityGrid g = rockGrid();
  g.elevation[g.index(38, 50)] = 0.5f;  // a rock cell at (0.85, 2.05)
  const GridTerrainMap two(g);
  EXPECT_TRUE(two.floorObstructed(by_rock, Vec3d(0.8, 2.8, 0), c, true));
}

// A rock lower than the body capsule (0.3 m, in the terrain map only: the capsule passes over
// it) in the middle of a corridor. With the floor check no edge of G_L or G_PW passes it within
// the floor radius, unless that part of the edge runs over the rock itself (the confidence judges
// that); without the check edges do, and the path still goes past the rock.
TEST(HierarchicalPlanner, EdgesKeepTheFloorClearanceFromARockTheCapsulePasses) {
  CorridorWorld w;
  w.corridors = {Box2{-2, 20, -1.5, 1.5}};
  TraversabilityGrid grid;
  grid.header.frame_id = "map";
  grid.geometry = GridGeometry{Vec2d(-3.0, -3.0), 0.1, 160, 60};
  grid.allocate();
  std::vector<Vec2d> rock;
  for (int iy = 0; iy < grid.geometry.size_y; ++iy) {
    for (int ix = 0; ix < grid.geometry.size_x; ++ix) {
      const Vec2d c = grid.geometry.cellCenter(ix, iy);
      if (!w.inCorridor(c.x(), c.y())) {  // the walls, as the LiDAR maps them: high cells
        grid.elevation[grid.index(ix, iy)] = 1.0f;
        grid.traversability[grid.index(ix, iy)] = 0.0f;
        continue;
      }
      const bool on_rock = std::abs(c.x() - 3.0) < 0.2 && std::abs(c.y()) < 0.2;
      if (on_rock) rock.push_back(c);
      grid.elevation[grid.index(ix, iy)] = on_rock ? 0.3f : 0.0f;
      grid.traversability[grid.index(ix, iy)] = on_rock ? 0.0f : 1.0f;
    }
  }
  const GridTerrainMap terrain(grid);
  const auto onRock = [](const Vec2d& p) {
    return std::abs(p.x() - 3.0) < 0.2 && std::abs(p.y()) < 0.2;
  };
  // Edges (not at the root) that come within `radius` of a rock cell beside the rock.
  const auto brushing = [&](const IndexedGraph& g, double radius) {
    int n = 0;
    for (const auto& e : g.graph.edges()) {
      if (e.a == 0 || e.b == 0) continue;
      const Vec2d a = g.nodes[e.a].position.head<2>(), b = g.nodes[e.b].position.head<2>();
      for (const Vec2d& c : rock) {
        const Vec2d nearest = closestOnSegment(c, a, b);
        if ((c - nearest).norm() <= radius && !onRock(nearest)) {
          ++n;
          break;
        }
      }
    }
    return n;
  };
  for (const double floor_radius : {0.5, 0.0}) {
    HierarchicalPlannerConfig c;
    c.local_graph.half_extent_xy_m = 9.0;
    c.local_graph.half_extent_z_m = 1.0;
    c.local_graph.max_nodes = 400;
    c.local_graph.seed = 3;
    c.gain.sensor_range_m = 6.0;
    c.gain.gain.phi_min = 0.65;
    c.local_graph.floor.radius_m = floor_radius;
    HierarchicalPlanner planner(c);
    const PlanResult r = planner.plan(PlanarPose{Vec3d(0, 0, 0.1), 0.0}, &terrain, w);
    ASSERT_EQ(r.decision.decision, Decision::kExplore) << r.decision.reason;
    EXPECT_GT(r.paths[r.decision.path_index].positions.back().x(), 4.0);  // past the rock
    if (floor_radius > 0.0) {
      EXPECT_EQ(brushing(r.local, 0.5), 0);
      EXPECT_EQ(brushing(r.pathways, 0.5), 0);
    } else {
      EXPECT_GT(brushing(r.local, 0.5), 10);
    }
  }
}

// A root whose edges lead one way only reaches further: every node within
// root_neighbour_radius_m that it is not joined to and whose edge is free, nearest first; not a
// node it is joined to, beyond the reach, or behind a wall.
TEST(LocalGraphBuilder, TheRootReachesFurtherToNodesItIsNotJoinedTo) {
  CorridorWorld w;
  w.corridors = {Box2{-3, 10, -1.5, 1.5}};
  LocalGraphConfig c;  // root_neighbour_radius_m 2.5
  LocalGraphBuilder builder(c);
  IndexedGraph g;
  const auto node = [&](double x, double y) {
    GraphNode n;
    n.id = NodeId(g.nodes.size() + 1);
    n.position = Vec3d(x, y, c.node_height_m);
    return g.addNode(n);
  };
  const std::size_t root = node(0.0, 0.0);
  const std::size_t behind = node(-1.2, 0.5);
  node(-1.2, -0.5);                                 // behind too, joined to the first only
  const std::size_t ahead = node(2.0, 0.0);         // 2.0 m: past the usual 1.6 m
  const std::size_t ahead_left = node(2.2, 0.8);    // 2.34 m
  const std::size_t far = node(2.6, 0.0);           // beyond the reach
  const std::size_t behind_wall = node(-0.5, 2.2);  // 2.26 m, the corridor's wall between
  g.addEdge(root, behind);
  g.addEdge(behind, 2);
  ASSERT_EQ(g.graph.edgeCount(), 2u);
  const std::size_t added = builder.reachFurtherFromRoot(&g, &w, w);
  EXPECT_EQ(added, 3u);  // (-1.2, -0.5), ahead, ahead_left
  std::vector<std::size_t> joined;
  for (const auto& e : g.graph.edges()) {
    if (e.a == root) joined.push_back(e.b);
    if (e.b == root) joined.push_back(e.a);
  }
  std::sort(joined.begin(), joined.end());
  EXPECT_EQ(joined, (std::vector<std::size_t>{behind, 2, ahead, ahead_left}));
  for (const std::size_t n : {far, behind_wall}) {
    EXPECT_EQ(std::count(joined.begin(), joined.end(), n), 0) << "node " << n;
  }
  EXPECT_EQ(builder.reachFurtherFromRoot(&g, &w, w), 0u);  // nothing left to join
  LocalGraphConfig aerial = c;
  aerial.mode = PlannerMode::kAerial;
  IndexedGraph g2 = g;
  EXPECT_EQ(LocalGraphBuilder(aerial).reachFurtherFromRoot(&g2, &w, w), 0u);  // ground only
}

// The floor's end along a path into stairs_gallery's pit branch, on the mission's 0.04 m grid:
// LiDAR ring gaps (three unseen rows in ten) before the rim at y = 8.75 are bridged by the gap
// fill, and the pit's unseen floor ends the floor one gap fill radius past the rim.
TEST(GridTerrainMap, TheFloorAlongAPathEndsPastAPitsRimByTheGapFill) {
  TraversabilityGrid g;
  g.header.frame_id = "map";
  g.geometry.origin_m = Vec2d(10.0, 4.0);
  g.geometry.resolution_m = 0.04;
  g.geometry.size_x = 100;
  g.geometry.size_y = 250;  // y in [4, 14)
  g.allocate();
  for (int iy = 0; iy < g.geometry.size_y; ++iy) {
    for (int ix = 0; ix < g.geometry.size_x; ++ix) {
      const double y = g.geometry.cellCenter(ix, iy).y();
      const bool ring_gap = iy % 10 < 3;
      const bool seen = (y < 8.75 && !ring_gap) || y > 12.5;
      g.elevation[g.index(ix, iy)] = seen ? 0.0f : std::nanf("");
      g.traversability[g.index(ix, iy)] = seen ? 1.0f : std::nanf("");
    }
  }
  const GridTerrainMap map(g, 0.2);
  Path3d path;
  for (double y = 5.0; y <= 13.0 + 1e-9; y += 0.5) path.push_back(Vec3d(12.0, y, 0.5));
  FloorRuleConfig rule;
  rule.max_gap_m = 1.5;  // the pit is wider than the ring gaps bridged
  const double end = floorEndAlong(path, map, rule).at_m;
  EXPECT_GT(end, 8.75 + 0.15 - 5.0);  // the path starts at y = 5; samples every 0.05 m
  EXPECT_LE(end, 8.75 + 0.2 + rule.step_m - 5.0 + 1e-9);
  // Without the pit, the ring gaps do not end it.
  for (int iy = 0; iy < g.geometry.size_y; ++iy) {
    for (int ix = 0; ix < g.geometry.size_x; ++ix) {
      if (iy % 10 >= 3) g.elevation[g.index(ix, iy)] = 0.0f;
    }
  }
  EXPECT_EQ(floorEndAlong(path, GridTerrainMap(g, 0.2), rule).at_m,
            std::numeric_limits<double>::infinity());
}

TEST(LocalGraphConfig, FloorClearanceIsValidated) {
  LocalGraphConfig c;
  c.floor.radius_m = 0.0;  // off
  EXPECT_NO_THROW(c.validate());
  c.floor.radius_m = -0.1;
  EXPECT_THROW(c.validate(), ConfigError);
  c = LocalGraphConfig{};
  c.floor.max_rise_m = 0.0;
  EXPECT_THROW(c.validate(), ConfigError);
  c = LocalGraphConfig{};
  c.floor.min_trav = 1.5;
  EXPECT_THROW(c.validate(), ConfigError);
  c.floor.min_trav = std::nan("");
  EXPECT_THROW(c.validate(), ConfigError);
}

}  // namespace
}  // namespace me
