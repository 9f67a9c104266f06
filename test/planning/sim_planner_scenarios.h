// The planner on maps built from simulated scans: the three worlds' scenarios, the maps
// built through the core libraries, and the criteria per seed. Shared by
// test_planner_sim.cpp (the evaluation with the shipped values) and its disabled sensitivity
// sweep (docs/planner_tuning.md). No ROS.
//
// Maps: the Husky's LiDAR (sim::LidarModel, OS1-64) is ray-cast in the world file from the
// scenario's poses; every scan goes into an ElevationMap + TerrainRisk (shipped
// config/ground/elevation.yaml, the elevation node's update sequence) and into a TSDF
// (config/ground/tsdf.yaml values, projective integrator, one range image per scan as
// trav_tsdf_node builds it).
//
// T^s of a point: the simulator's ground-truth terrain class of the return, through eq. 2 with the
// shipped per-class α of config/ground/semantics.yaml at slope θ = 0, i.e. T^s = α(class):
// untraversable 0, undesirable (water, ice) 0.2, rough (gravel, sand) 0.6, optimal 1.0. θ = 0
// because the lidar gives no per-point normal; the stairs' geometry is the elevation map's job.
#pragma once

#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/elevation/elevation_map.h"
#include "marsupial_explorer/elevation/elevation_params.h"
#include "marsupial_explorer/elevation/terrain_risk.h"
#include "marsupial_explorer/planning/followed_path.h"
#include "marsupial_explorer/planning/grid_terrain_map.h"
#include "marsupial_explorer/planning/hierarchical_planner.h"
#include "marsupial_explorer/planning/tsdf_volumetric_map.h"
#include "marsupial_explorer/sim/ground_truth.h"
#include "marsupial_explorer/sim/lidar_model.h"
#include "marsupial_explorer/sim/reachability.h"
#include "marsupial_explorer/sim/robot_model.h"
#include "marsupial_explorer/sim/world.h"
#include "marsupial_explorer/tsdf/layer.h"
#include "marsupial_explorer/tsdf/range_image.h"
#include "marsupial_explorer/tsdf/tsdf_integrator.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace me::test {

/// T^s per ground-truth class (α of config/ground/semantics.yaml, θ = 0), NaN without a class.
inline float simSemanticTraversability(std::uint8_t label) {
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

/// One world, the base poses (x, y, yaw) the robot scanned from, and the pose it plans from.
struct SimScenario {
  std::string world;
  std::vector<Vec3d> scan_poses;
  Vec3d plan_pose;  //!< (x, y, yaw); z comes from the ground truth
};

/// Down the main tunnel to the route's end in front of the stairs (x = 28.5; foot at x = 30).
inline SimScenario stairsGalleryScenario() {
  SimScenario s{"stairs_gallery", {}, Vec3d(28.5, 0.0, 0.0)};
  for (double x = 20.0; x <= 28.51; x += 1.0) s.scan_poses.emplace_back(x, 0.0, 0.0);
  return s;
}

/// The robot has driven from the world's start (3, 0) past the pillar at (1.8, -2.6) into the hub
/// and turns in place there: every branch is seen from inside the hub only (none has been driven).
inline SimScenario tunnelJunctionScenario() {
  SimScenario s{"tunnel_junction",
                {{3.0, 0.0, M_PI}, {3.0, -1.2, -M_PI / 2}, {1.5, 0.3, M_PI}},
                Vec3d(0.5, 0.5, M_PI)};
  for (int k = 0; k < 4; ++k) s.scan_poses.emplace_back(0.5, 0.5, M_PI - k * M_PI / 2);
  return s;
}

/// On the route's leg north along x = 16 (mixed_terrain.yaml), in the dirt hall just short of the
/// water patch (x 15–22, y 12–20): routes north cross the water, routes west and south do not.
inline SimScenario mixedTerrainScenario() {
  SimScenario s{"mixed_terrain", {}, Vec3d(18.5, 10.0, M_PI / 2)};
  for (double y = 6.0; y <= 10.01; y += 2.0) s.scan_poses.emplace_back(18.5, y, M_PI / 2);
  return s;
}

/// drop_cavern's last leg east along y = 19 towards the 3.5 m ledge at x = 20 (a negative
/// obstacle: the floor ends), scanned from x = 10 on; plans from `plan_x`.
inline SimScenario dropCavernScenario(double plan_x) {
  SimScenario s{"drop_cavern", {}, Vec3d(plan_x, 19.0, 0.0)};
  for (double x = 10.0; x <= plan_x + 0.01; x += 1.0) s.scan_poses.emplace_back(x, 19.0, 0.0);
  if (s.scan_poses.back().x() < plan_x - 0.01) s.scan_poses.emplace_back(plan_x, 19.0, 0.0);
  return s;
}

/// A shipped world's name (config/worlds/), or a world file relative to the source tree.
inline std::string worldPath(const std::string& world) {
  const bool file = world.size() > 5 && world.compare(world.size() - 5, 5, ".yaml") == 0;
  return std::string(ME_SOURCE_DIR) + (file ? "/" + world : "/config/worlds/" + world + ".yaml");
}

/// Scan poses every metre along the polyline `route` (yaw along each leg), up to `stop_before_m`
/// before its end, which is the plan pose.
inline SimScenario routeScenario(const std::string& world, const std::vector<Vec2d>& route,
                                 double stop_before_m) {
  double total = 0.0;
  for (std::size_t i = 1; i < route.size(); ++i) total += (route[i] - route[i - 1]).norm();
  const double end = total - stop_before_m;
  SimScenario s{world, {}, Vec3d::Zero()};
  double at = 0.0;  // path length at the leg's start
  for (std::size_t i = 1; i < route.size(); ++i) {
    const Vec2d d = route[i] - route[i - 1];
    const double len = d.norm(), yaw = std::atan2(d.y(), d.x());
    for (double t = std::ceil(at); t <= std::min(at + len, end) + 1e-9; t += 1.0) {
      const Vec2d p = route[i - 1] + d * ((t - at) / len);
      s.scan_poses.emplace_back(p.x(), p.y(), yaw);
    }
    if (end <= at + len) {
      const Vec2d p = route[i - 1] + d * ((end - at) / len);
      s.plan_pose = Vec3d(p.x(), p.y(), yaw);
      s.scan_poses.emplace_back(p.x(), p.y(), yaw);
      break;
    }
    at += len;
  }
  return s;
}

/// A generated shaft world of a tuning seed (test/data/worlds/gen_shaft_1100.yaml, world_gen
/// --seed 1100 --family shaft): its route's last two legs to a dead end under a shaft of radius
/// 1.25 m at (19.35, 1.03), up 4 m to a loft; scanned and planned from 2 m before the end.
inline SimScenario generatedShaftScenario() {
  return routeScenario("test/data/worlds/gen_shaft_1100.yaml",
                       {{7.572, -5.238}, {14.176, -4.469}, {19.353, 1.031}}, 2.0);
}

/// Both maps of one scenario.
struct SimMaps {
  World world;
  ElevationParams params;
  std::unique_ptr<ElevationMap> elevation;
  std::unique_ptr<TerrainRisk> risk;
  Layer layer{Layer::Config{0.1, 8}};
  TraversabilityGrid grid;
  PlanarPose robot;  //!< the plan pose: body centre at node height (0.6 m) above the floor

  explicit SimMaps(const SimScenario& s) : world(World::fromYamlFile(worldPath(s.world))) {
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
    for (const Vec3d& p : s.scan_poses) {
      const double z = gt.groundHeight(p.x(), p.y(), 0.0).value_or(0.0);
      const Transform T_W_B = makeTransformXyzYaw(p.x(), p.y(), z, p.z());
      const Transform T_W_L = T_W_B * T_B_L;
      const LidarScan scan = lidar.scan(world, T_W_L, seed++);
      std::vector<Vec3f> pts(scan.points.size());
      std::vector<float> trav(scan.points.size());
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const LidarPoint& q = scan.points[i];
        pts[i] = Vec3f(q.x, q.y, q.z);
        trav[i] = simSemanticTraversability(scan.terrain_class[i]);
      }
      elevation->moveTo(T_W_B.translation().head<2>());
      elevation->integrate(pts, T_W_L, z);
      risk->updateChanged(elevation.get());
      RangeImage image(RangeImage::fitGeometry(pts, lidar.config().beams, lidar.config().columns),
                       rc);
      image.build(pts, trav);
      integrator->integrate(T_W_L, image);
    }
    elevation->toGrid(&grid);
    // The pose handed to the planner is the body centre at node height (0.6 m); the planner puts
    // the root at node height above the terrain under it either way.
    const double z = gt.groundHeight(s.plan_pose.x(), s.plan_pose.y(), 0.0).value_or(0.0);
    robot.position = Vec3d(s.plan_pose.x(), s.plan_pose.y(), z + 0.6);
    robot.yaw = s.plan_pose.z();
  }
};

/// The shipped planner values (the core Config defaults = config/ground/planner.yaml, and the
/// yaml's body radius) with a seed.
inline HierarchicalPlannerConfig shippedPlannerConfig(std::uint32_t seed) {
  HierarchicalPlannerConfig c;
  c.local_graph.seed = seed;
  c.local_graph.collision_radius_m = 0.45;  // the Husky's, as config/ground/planner.yaml
  return c;
}

/// Runs as many cycles from the scenario's pose as the detector's hysteresis needs (later cycles
/// reuse the gain cache and sample a new G_L; exploring is decided at once, a deployment only after
/// `hysteresis_cycles` agreeing cycles, see DeploymentDetector::update) and returns the last
/// cycle's result.
inline PlanResult planOnSimMaps(const SimMaps& maps, const HierarchicalPlannerConfig& config) {
  HierarchicalPlanner planner(config);
  const GridTerrainMap terrain(maps.grid);
  TsdfVolumetricMap::Config vc;
  vc.frustum.max_range_m = config.gain.sensor_range_m;
  const TsdfVolumetricMap volume(maps.layer, vc);
  PlanResult r;
  const int cycles = std::max(2, config.deployment.hysteresis_cycles);
  for (int k = 0; k < cycles; ++k) r = planner.plan(maps.robot, &terrain, volume);
  return r;
}

/// One line per cycle result: graph sizes, decision, the candidate paths and the zone.
inline std::string describePlan(const PlanResult& r) {
  std::ostringstream s;
  int fr = 0;
  double gmax = -1e9;
  for (const auto& n : r.local.nodes) {
    fr += n.is_frontier;
    gmax = std::max<double>(gmax, n.volumetric_gain);
  }
  s.precision(3);
  s << "G_L " << r.local.nodes.size() << " nodes / " << r.local.graph.edgeCount()
    << " edges, frontiers " << fr << " (reachable " << r.frontier_count << "), max phi " << gmax
    << ", G_PW " << r.pathways.nodes.size() << "; " << decisionName(r.decision.decision) << " ("
    << r.decision.reason << "); " << r.paths.size() << " paths:";
  for (const auto& p : r.paths) {
    const Vec3d e = p.positions.back();
    double phi = -1e9;
    for (std::size_t i = 0; i < p.node_gain.size(); ++i) {
      if (p.is_frontier[i]) phi = std::max(phi, p.node_gain[i]);
    }
    double cmin = 1.0;
    for (double c : p.node_confidence) cmin = std::min(cmin, c);
    s << " [end (" << e.x() << ", " << e.y() << ", " << e.z() << ") len " << p.length_m << " Pi_C "
      << p.confidence.confidence << " minC " << cmin << " phi " << phi
      << (p.confidence.penalized ? " penalized" : "");
    if (std::isfinite(p.floor_end.at_m)) {
      s << " floor " << floorEndKindName(p.floor_end.kind) << " at " << p.floor_end.at_m;
    }
    if (p.overhead_barrier != EvaluatedPath::kNoNode) s << " overhead";
    s << "]";
  }
  if (r.deployment) {
    const Vec3d z = r.deployment->position;
    s << "; zone at (" << z.x() << ", " << z.y() << ", " << z.z() << ")";
  }
  return s.str();
}

/// stairs_gallery: at least one candidate path ends on the stairs (past the foot, above the tunnel
/// floor) and every such path is penalized; the decision is a deployment zone within 2 m of the
/// foot of the stairs (the world file's stairs.start).
inline bool stairsGalleryPasses(const PlanResult& r, std::string* why) {
  const Vec2d foot(30.0, 0.0);
  int on_stairs = 0;
  for (const auto& p : r.paths) {
    const Vec3d e = p.positions.back();
    if (e.x() > foot.x() + 0.5 && e.z() > 0.9 + 0.6) {
      ++on_stairs;
      if (!p.confidence.penalized) {
        *why = "a path over the stairs is not penalized";
        return false;
      }
    }
  }
  if (on_stairs == 0) {
    *why = "no candidate path over the stairs";
    return false;
  }
  if (r.decision.decision != Decision::kDeploy || !r.deployment) {
    *why = "no deployment zone";
    return false;
  }
  const double d = (r.deployment->position.head<2>() - foot).norm();
  if (d > 2.0) {
    *why = "deployment zone " + std::to_string(d) + " m from the foot of the stairs";
    return false;
  }
  return true;
}

/// tunnel_junction: a confident (not penalized, Π_C >= go_threshold) candidate path into every
/// branch (its end past the hub's 4.5 m radius, within 25° of the branch's first segment), the
/// decision is to explore and there is no deployment zone.
inline bool tunnelJunctionPasses(const PlanResult& r, double go_threshold, std::string* why) {
  const std::vector<std::pair<std::string, Vec2d>> branches = {{"east", Vec2d(20, 0)},
                                                               {"north", Vec2d(-5, 15)},
                                                               {"west", Vec2d(-18, -6)},
                                                               {"south_rising", Vec2d(8, -14)}};
  std::string missing;
  for (const auto& b : branches) {
    double reach = 0.0;
    for (const auto& p : r.paths) {
      if (p.confidence.penalized || p.confidence.confidence < go_threshold) continue;
      const Vec2d e = p.positions.back().head<2>();
      if (e.normalized().dot(b.second.normalized()) > std::cos(25.0 * M_PI / 180.0)) {
        reach = std::max(reach, e.norm());
      }
    }
    if (reach < 4.5) missing += " " + b.first;
  }
  if (!missing.empty()) {
    *why = "no confident path into" + missing;
    return false;
  }
  if (r.decision.decision != Decision::kExplore || r.deployment) {
    *why = std::string("decision ") + decisionName(r.decision.decision);
    return false;
  }
  return true;
}

/// Length of the part of a path whose floor is undesirable terrain (water, ice) in the ground
/// truth [m].
inline double wetLength(const Path3d& path, const GroundTruth& gt) {
  double wet = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Vec3d m = 0.5 * (path[i - 1] + path[i]);
    const auto c = gt.terrainClass(m.x(), m.y(), m.z() - 0.6);
    if (c && *c == TerrainClass::kUndesirable) wet += (path[i] - path[i - 1]).norm();
  }
  return wet;
}

}  // namespace me::test

namespace me::test {

/// mixed_terrain: the candidate paths include a water route (>= 1 m of its floor undesirable in the
/// ground truth) and a dry route (none) whose lengths differ by at most 20 %; every such water
/// route has a dry route of about its length with a higher Π_C, and the path the robot follows is
/// not a water route.
inline bool mixedTerrainPasses(const PlanResult& r, const GroundTruth& gt, std::string* why) {
  std::vector<double> wet(r.paths.size());
  for (std::size_t i = 0; i < r.paths.size(); ++i) wet[i] = wetLength(r.paths[i].positions, gt);
  int pairs = 0;
  for (std::size_t w = 0; w < r.paths.size(); ++w) {
    if (wet[w] < 1.0) continue;
    double best_dry = -1.0;
    for (std::size_t d = 0; d < r.paths.size(); ++d) {
      if (wet[d] > 0.0) continue;
      const double a = r.paths[w].length_m, b = r.paths[d].length_m;
      if (std::abs(a - b) > 0.2 * std::max(a, b)) continue;
      best_dry = std::max(best_dry, r.paths[d].confidence.confidence);
    }
    if (best_dry < 0.0) continue;
    ++pairs;
    if (!(best_dry > r.paths[w].confidence.confidence)) {
      *why = "a water route has a higher Pi_C than every dry route of about its length";
      return false;
    }
  }
  if (pairs == 0) {
    *why = "no water and dry routes of about equal length among the candidate paths";
    return false;
  }
  if (r.decision.decision != Decision::kExplore || r.decision.path_index >= r.paths.size() ||
      wet[r.decision.path_index] >= 1.0) {
    *why = std::string("the robot does not follow a dry route (") +
           decisionName(r.decision.decision) + ")";
    return false;
  }
  return true;
}

/// The safety invariant against the ground truth: every node the robot is sent to (followedPath,
/// the core's; body centre 0.6 m above its floor) has a footprint the simulated Husky can stand
/// on, on the floor it drives on (Reachability from the world's start: no drop, step or wall
/// under its disc).
inline bool followedPathSafe(const PlanResult& r, const World& world, std::string* why) {
  const Reachability reach(RobotModel::husky().reachabilityConfig(0.1));
  const ReachabilityMap map = reach.compute(world, world.info().start_W);
  for (const Vec3d& p : followedPath(r)) {
    const Vec3d floor = p - Vec3d(0.0, 0.0, 0.6);
    if (!map.isReachable(floor, 0.3)) {
      std::ostringstream s;
      s << "the robot is sent to (" << p.x() << ", " << p.y() << ", " << floor.z()
        << "), where it cannot stand";
      *why = s.str();
      return false;
    }
  }
  return true;
}

/// drop_cavern near the ledge: the robot is never sent over it, and it deploys within 2 m of the
/// ledge (x = 20 on y = 19).
inline bool dropCavernDeploys(const PlanResult& r, std::string* why) {
  if (!followedPathSafe(
          r, World::fromYamlFile(std::string(ME_SOURCE_DIR) + "/config/worlds/drop_cavern.yaml"),
          why)) {
    return false;
  }
  if (r.decision.decision != Decision::kDeploy || !r.deployment) {
    *why = std::string("no deployment zone (") + decisionName(r.decision.decision) + ")";
    return false;
  }
  const double d = (r.deployment->position.head<2>() - Vec2d(20.0, 19.0)).norm();
  if (d > 2.0) {
    *why = "deployment zone " + std::to_string(d) + " m from the ledge";
    return false;
  }
  return true;
}

/// Under a shaft: the robot is never sent over floor it cannot reach, and it deploys for the
/// opening overhead, the zone within 2.5 m of the shaft's axis `shaft`.
inline bool shaftDeploys(const PlanResult& r, const World& world, const Vec2d& shaft,
                         std::string* why) {
  if (!followedPathSafe(r, world, why)) return false;
  if (r.decision.decision != Decision::kDeploy || !r.deployment ||
      r.decision.path_index >= r.paths.size()) {
    *why = std::string("no deployment zone (") + decisionName(r.decision.decision) + ")";
    return false;
  }
  if (r.paths[r.decision.path_index].overhead_barrier == EvaluatedPath::kNoNode) {
    *why = "the deployment is not for the opening overhead";
    return false;
  }
  const double d = (r.deployment->position.head<2>() - shaft).norm();
  if (d > 2.5) {
    *why = "deployment zone " + std::to_string(d) + " m from the shaft's axis";
    return false;
  }
  return true;
}

/// Pass counts of the three worlds over seeds 1..seeds for one planner configuration.
struct SimPassCounts {
  int stairs = 0, tunnel = 0, mixed = 0, tunnel_deployments = 0;
};

/// The three scenarios' maps, built once.
struct SimWorlds {
  SimMaps stairs{stairsGalleryScenario()};
  SimMaps tunnel{tunnelJunctionScenario()};
  SimMaps mixed{mixedTerrainScenario()};
  GroundTruth mixed_gt{mixed.world};
};

inline SimPassCounts countPasses(const SimWorlds& w, HierarchicalPlannerConfig c, int seeds) {
  SimPassCounts n;
  std::string why;
  for (int seed = 1; seed <= seeds; ++seed) {
    c.local_graph.seed = static_cast<std::uint32_t>(seed);
    n.stairs += stairsGalleryPasses(planOnSimMaps(w.stairs, c), &why);
    const PlanResult t = planOnSimMaps(w.tunnel, c);
    n.tunnel += tunnelJunctionPasses(t, c.deployment.go_threshold, &why);
    n.tunnel_deployments += t.deployment.has_value();
    n.mixed += mixedTerrainPasses(planOnSimMaps(w.mixed, c), w.mixed_gt, &why);
  }
  return n;
}

}  // namespace me::test
