// The hierarchical planner on maps built from simulated scans (issue 7, "On maps built from the
// simulator's ground truth through the core libraries"): the Husky's LiDAR (sim::LidarModel,
// OS1-64) is ray-cast in the world files from poses along each world's route, every scan goes into
// an ElevationMap + TerrainRisk (shipped config/ground/elevation.yaml, the elevation node's update
// sequence) and into a TSDF (config/ground/tsdf.yaml values, projective integrator, one range image
// per scan as trav_tsdf_node builds it). No ROS.
//
// T^s of a point: the simulator's ground-truth terrain class of the return, through eq. 2 with the
// shipped per-class α of config/ground/semantics.yaml at slope θ = 0, i.e. T^s = α(class):
// untraversable 0, undesirable (water, ice) 0.2, rough (gravel, sand) 0.6, optimal 1.0. θ = 0
// because the lidar gives no per-point normal; the stairs' geometry is the elevation map's job.
//
// The planner runs with the shipped config/ground/planner.yaml values (20 m box, 600 nodes,
// Φ_min 0.6, eqs. 7–8 weights, go 0.9, Φ_deploy 0.8, hysteresis 3), several cycles per seed
// (seed = LocalGraphConfig::seed) from the last pose, and the decision after the last cycle is
// checked against the world file's geometry.
//
// STATUS (2026-12-15): both tests FAIL with the current planner and shipped values, so the cmake
// block is not registered. On these maps no node reachable in G_L has Φ > Φ_min = 0.6 (max Φ 0.16
// in stairs_gallery, 0.43 in tunnel_junction): the scans map the TSDF out to 20 m, the nodes stay
// on the 10 m elevation map (GridTerrainMap has no TSDF-surface fallback) and the 10 m frustum
// sees almost no unknown space, so there are no frontiers, no candidate paths and the decision is
// no_path. The printed diagnostics (frustum counts against a voxel-by-voxel reference, Φ, G_L
// size, per-path Π_C, the zone) show what the planner does.
#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/elevation/elevation_map.h"
#include "marsupial_explorer/elevation/elevation_params.h"
#include "marsupial_explorer/elevation/terrain_risk.h"
#include "marsupial_explorer/planning/grid_terrain_map.h"
#include "marsupial_explorer/planning/hierarchical_planner.h"
#include "marsupial_explorer/planning/tsdf_volumetric_map.h"
#include "marsupial_explorer/sim/ground_truth.h"
#include "marsupial_explorer/sim/lidar_model.h"
#include "marsupial_explorer/sim/robot_model.h"
#include "marsupial_explorer/sim/world.h"
#include "marsupial_explorer/tsdf/layer.h"
#include "marsupial_explorer/tsdf/range_image.h"
#include "marsupial_explorer/tsdf/tsdf_integrator.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace me {
namespace {

const std::string kWorlds = std::string(ME_SOURCE_DIR) + "/config/worlds/";
constexpr int kCycles = 4;            // hysteresis_cycles (3) + 1
constexpr double kBranchReach = 4.5;  // hub radius of tunnel_junction.yaml

/// T^s per ground-truth class (α of config/ground/semantics.yaml, θ = 0), NaN without a class.
float semanticTraversability(std::uint8_t label) {
  switch (label) {
    case static_cast<std::uint8_t>(TerrainClass::kUntraversable):
      return 0.0f;
    case static_cast<std::uint8_t>(TerrainClass::kUndesirable):
      return 0.2f;
    case static_cast<std::uint8_t>(TerrainClass::kRough):
      return 0.6f;
    case static_cast<std::uint8_t>(TerrainClass::kOptimal):
      return 1.0f;
    default:
      return kUnknownF;
  }
}

/// Both maps of one world, built from scans at the given base poses (x, y, yaw).
struct SimMaps {
  World world;
  ElevationParams params;
  std::unique_ptr<ElevationMap> elevation;
  std::unique_ptr<TerrainRisk> risk;
  Layer layer{Layer::Config{0.1, 8}};
  TraversabilityGrid grid;
  PlanarPose last;

  SimMaps(const std::string& world_name, const std::vector<Vec3d>& poses)
      : world(World::fromYamlFile(kWorlds + world_name + ".yaml")) {
    loadParametersYaml(std::string(ME_SOURCE_DIR) + "/config/ground/elevation.yaml", &params);
    elevation = std::make_unique<ElevationMap>(params.map);
    risk = std::make_unique<TerrainRisk>(params.risk);
    TsdfIntegratorConfig ic;  // config/ground/tsdf.yaml
    ic.truncation_distance_m = 0.3f;
    ic.method = "projective";
    auto integrator = makeTsdfIntegrator(ic, &layer);
    RangeImage::Config rc;
    rc.max_range_m = 20.f;
    rc.min_range_m = 0.4f;
    rc.clearing_range_m = 10.f;
    const GroundTruth gt(world);
    const LidarModel lidar;
    const Transform T_B_L = RobotModel::husky().T_B_L();
    std::uint64_t seed = 1;
    for (const Vec3d& p : poses) {
      const double z = gt.groundHeight(p.x(), p.y(), 0.0).value_or(0.0);
      const Transform T_W_B = makeTransformXyzYaw(p.x(), p.y(), z, p.z());
      const Transform T_W_L = T_W_B * T_B_L;
      const LidarScan scan = lidar.scan(world, T_W_L, seed++);
      std::vector<Vec3f> pts(scan.points.size());
      std::vector<float> trav(scan.points.size());
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const LidarPoint& q = scan.points[i];
        pts[i] = Vec3f(q.x, q.y, q.z);
        trav[i] = semanticTraversability(scan.terrain_class[i]);
      }
      elevation->moveTo(T_W_B.translation().head<2>());
      elevation->integrate(pts, T_W_L, z);
      risk->updateChanged(elevation.get());
      RangeImage image(RangeImage::fitGeometry(pts, lidar.config().beams, lidar.config().columns),
                       rc);
      image.build(pts, trav);
      integrator->integrate(T_W_L, image);
      // The robot pose handed to the planner is the body centre at node height (0.6 m), not
      // base_link on the floor as graph_planner_node does: GridTerrainMap::groundHeight reads one
      // 4 cm cell, the 64-beam scans leave many cells under the robot empty, and a root on an
      // empty cell keeps the pose's z, so a floor-level root's edges all hit the floor.
      last.position = T_W_B.translation() + Vec3d(0, 0, 0.6);
      last.yaw = p.z();
    }
    elevation->toGrid(&grid);
    std::size_t known = 0;
    for (float t : grid.traversability) known += std::isfinite(t);
    std::cout << world_name << ": " << poses.size() << " scans, " << known
              << " grid cells with T^g, grid origin (" << grid.geometry.origin_m.transpose()
              << ", z " << grid.origin_z_m << "), " << layer.blocks().size() << " TSDF blocks\n";
    {
      const GridTerrainMap t(grid);
      for (double dx : {-3.0, -2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0, 3.0}) {
        const auto h = t.groundHeight(last.position.x() + dx, last.position.y(), 0.6);
        std::cout << "  ground at dx " << dx << ": " << (h ? std::to_string(*h) : "none") << "\n";
      }
    }
  }
};

HierarchicalPlannerConfig shippedConfig(std::uint32_t seed) {
  HierarchicalPlannerConfig c;  // config/ground/planner.yaml
  c.local_graph.half_extent_xy_m = 10.0;
  c.local_graph.max_nodes = 600;
  c.local_graph.node_height_m = 0.6;
  c.local_graph.collision_radius_m = 0.3;
  c.local_graph.seed = seed;
  c.gain.sensor_range_m = 10.0;
  c.gain.gain.phi_min = 0.6;
  c.confidence.w_g = 3.0;
  c.confidence.w_s = 3.0;
  c.confidence.w_v = 0.5;
  c.confidence.c_crit = 0.97;
  c.confidence.lambda = 1.0;
  c.confidence.unknown_traversability = 0.5;
  c.deployment.go_threshold = 0.9;
  c.deployment.phi_deploy = 0.8;
  c.deployment.hysteresis_cycles = 3;
  return c;
}

std::string describePaths(const PlanResult& r) {
  std::ostringstream s;
  s << "G_L " << r.local.nodes.size() << " nodes, G_PW " << r.pathways.nodes.size() << ", "
    << decisionName(r.decision.decision) << " (" << r.decision.reason << "), " <<
      [&] {
        std::ostringstream d;
        int fr = 0;
        double gmax = -1e9, xmin = 1e9, xmax = -1e9;
        for (const auto& n : r.local.nodes) {
          fr += n.is_frontier;
          gmax = std::max<double>(gmax, n.volumetric_gain);
          xmin = std::min(xmin, n.position.x());
          xmax = std::max(xmax, n.position.x());
        }
        d << "[G_L edges " << r.local.graph.edgeCount() << ", frontiers " << fr << ", max gain "
          << gmax << ", x " << xmin << ".." << xmax << ", root z "
          << r.local.nodes.front().position.z() << "] ";
        return d.str();
      }()
    << r.frontier_count << " frontiers, " << r.paths.size() << " paths:";
  for (const auto& p : r.paths) {
    const Vec3d e = p.positions.back();
    s << " [end (" << e.x() << ", " << e.y() << ", " << e.z() << ") Pi_C "
      << p.confidence.confidence << (p.confidence.penalized ? " penalized" : "") << "]";
  }
  if (r.deployment) {
    const Vec3d z = r.deployment->position;
    s << "; zone at (" << z.x() << ", " << z.y() << ", " << z.z() << ")";
  }
  return s.str();
}

PlanResult planCycles(const SimMaps& maps, std::uint32_t seed) {
  HierarchicalPlanner planner(shippedConfig(seed));
  const GridTerrainMap terrain(maps.grid);
  const TsdfVolumetricMap volume(maps.layer, TsdfVolumetricMap::Config{});
  {
    const Transform T = makeTransformXyzYaw(maps.last.position.x(), maps.last.position.y(),
                                            maps.last.position.z() + 0.4, maps.last.yaw);
    const FrustumCounts c = volume.frustumCounts(T);
    // Reference: the frustum walked voxel by voxel (samples every subsample_m, stop at the first
    // occupied sample), to tell a map-query problem from a gain problem.
    const FrustumConfig f = TsdfVolumetricMap::Config{}.frustum;
    const float occ = 0.5f * static_cast<float>(maps.layer.voxelSize());
    FrustumCounts ref;
    const int steps = static_cast<int>(std::floor(f.max_range_m / f.subsample_m + 1e-9));
    for (const Vec3d& d : MapQueries::frustumDirections(f)) {
      for (int k = 1; k <= steps; ++k) {
        const TsdfVoxel* v =
            maps.layer.voxelAt(T.translation() + T.linear() * d * (k * f.subsample_m));
        const VoxelState st = v ? voxelState(*v, occ, 1e-4f) : VoxelState::kUnknown;
        if (st == VoxelState::kOccupied) {
          ++ref.occupied;
          break;
        }
        ++(st == VoxelState::kFree ? ref.free : ref.unknown);
      }
    }
    if (seed == 1)
      std::cout << "reference frustum: unknown " << ref.unknown << " free " << ref.free
                << " occupied " << ref.occupied << "\n";
    if (seed == 1)
      std::cout << "frustum at the root: unknown " << c.unknown << " free " << c.free
                << " occupied " << c.occupied << "\n";
  }
  PlanResult r;
  for (int k = 0; k < kCycles; ++k) r = planner.plan(maps.last, &terrain, volume);
  return r;
}

TEST(PlannerOnSimMaps, StairsGalleryDeploysAtTheFootOfTheStairs) {
  // Down the main tunnel to the route's end in front of the stairs (x = 28.5; foot at x = 30).
  std::vector<Vec3d> poses;
  for (double x = 20.0; x <= 28.51; x += 1.0) poses.emplace_back(x, 0.0, 0.0);
  poses.emplace_back(28.5, 0.0, 0.0);
  const auto t0 = std::chrono::steady_clock::now();
  const SimMaps maps("stairs_gallery", poses);
  const Vec3d foot(30.0, 0.0, 0.0);  // stairs.start of the world file
  std::cout << "stairs_gallery maps built in "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
            << " s\n";
  int near_foot = 0;
  const int seeds = 5;
  for (std::uint32_t seed = 1; seed <= seeds; ++seed) {
    const auto t1 = std::chrono::steady_clock::now();
    const PlanResult r = planCycles(maps, seed);
    std::cout << "stairs_gallery seed " << seed << " ("
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count()
              << " s): " << describePaths(r) << "\n";
    EXPECT_GT(r.frontier_count, 0u) << "seed " << seed << ": " << describePaths(r);
    // Every candidate path that ends on the stairs (past the foot, above the tunnel floor) is
    // penalized.
    for (const auto& p : r.paths) {
      const Vec3d e = p.positions.back();
      if (e.x() > foot.x() + 0.5 && e.z() > 0.9 + 0.6) {
        EXPECT_TRUE(p.confidence.penalized) << "seed " << seed << ": " << describePaths(r);
      }
    }
    if (r.decision.decision == Decision::kDeploy && r.deployment &&
        (r.deployment->position.head<2>() - foot.head<2>()).norm() <= 2.0) {
      ++near_foot;
    }
  }
  EXPECT_GE(near_foot, seeds - 1) << "deployment zones within 2 m of the stairs' foot";
}

TEST(PlannerOnSimMaps, TunnelJunctionHasAConfidentPathIntoEveryBranchAndNoDeployment) {
  // Along the route's return leg into the hub, then a turn in place at the hub.
  std::vector<Vec3d> poses = {{6.0, 0.4, M_PI}, {4.0, 0.45, M_PI}, {2.0, 0.5, M_PI}};
  for (int k = 0; k < 4; ++k) poses.emplace_back(0.5, 0.5, M_PI - k * M_PI / 2);
  const SimMaps maps("tunnel_junction", poses);
  // The branches' directions from the hub (first tunnel segment of each, world file).
  const std::vector<std::pair<std::string, Vec2d>> branches = {{"east", Vec2d(20, 0)},
                                                               {"north", Vec2d(-5, 15)},
                                                               {"west", Vec2d(-18, -6)},
                                                               {"south_rising", Vec2d(8, -14)}};
  const int seeds = 5;
  for (std::uint32_t seed = 1; seed <= seeds; ++seed) {
    const PlanResult r = planCycles(maps, seed);
    std::cout << "tunnel_junction seed " << seed << ": " << describePaths(r) << "\n";
    EXPECT_EQ(r.decision.decision, Decision::kExplore) << "seed " << seed;
    EXPECT_FALSE(r.deployment.has_value()) << "seed " << seed;
    for (const auto& b : branches) {
      bool found = false;
      double reach = 0.0;
      for (const auto& p : r.paths) {
        if (p.confidence.penalized || p.confidence.confidence < 0.9) continue;
        const Vec2d e = p.positions.back().head<2>();
        const double c = e.normalized().dot(b.second.normalized());
        if (c > std::cos(25.0 * M_PI / 180.0)) reach = std::max(reach, e.norm());
      }
      found = reach >= kBranchReach;
      std::cout << "  " << b.first << ": farthest confident path end " << reach << " m\n";
      EXPECT_TRUE(found) << "seed " << seed << ": no confident path into " << b.first << "; "
                         << describePaths(r);
    }
  }
}

}  // namespace
}  // namespace me
