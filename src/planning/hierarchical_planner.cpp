#include "marsupial_explorer/planning/hierarchical_planner.h"

#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/scoped_timer.h"
#include "marsupial_explorer/planning/floor_along_path.h"
#include "marsupial_explorer/planning/point_index.h"
#include "marsupial_explorer/planning/unified_graph.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_map>
#include <unordered_set>

namespace me {

const char* plannerStatusName(PlannerStatus s) {
  switch (s) {
    case PlannerStatus::kExploring:
      return "exploring";
    case PlannerStatus::kDeployment:
      return "deployment";
    case PlannerStatus::kRepositioning:
      return "repositioning";
    case PlannerStatus::kComplete:
      return "complete";
  }
  return "unknown";
}

void HierarchicalPlannerConfig::validate() const {
  local_graph.validate();
  gain.validate();
  clustering.validate();
  confidence.validate();
  deployment.validate();
  global_graph.validate();
  floor_rule.validate();
  overhead.validate();
  checkInRange(beyond_floor_pitch_rad, 0.0, M_PI / 2, "beyond_floor_pitch_rad");
  check(beyond_floor_ahead_m, GE, 0.0, "beyond_floor_ahead_m");
  check(footprint_length_m, GT, 0.0, "footprint_length_m");
  check(footprint_width_m, GT, 0.0, "footprint_width_m");
  check(shortcut_radius_m, GT, 0.0, "shortcut_radius_m");
  check(max_frontier_paths, GT, 0, "max_frontier_paths");
  check(eval_spacing_m, GT, 0.0, "eval_spacing_m");
  check(max_members_evaluated, GE, 0, "max_members_evaluated");
  if (local_graph.mode != mode) throw ConfigError("mode", "differs from local_graph.mode");
}

std::vector<CandidatePath> PlanResult::candidatePaths() const {
  std::vector<CandidatePath> out;
  for (const auto& p : paths) {
    out.push_back(CandidatePath{p.node_ids, static_cast<float>(p.confidence.confidence),
                                p.confidence.penalized});
  }
  return out;
}

namespace {
HierarchicalPlannerConfig withMode(HierarchicalPlannerConfig c) {
  c.local_graph.mode = c.mode;
  c.local_graph.floor_step_m = c.floor_rule.max_step_m;  // one step limit for graph and paths
  return c;
}
double secondsSince(const ScopedTimer& t) { return t.elapsedS(); }
}  // namespace

HierarchicalPlanner::HierarchicalPlanner(const HierarchicalPlannerConfig& config)
    : config_(withMode(config)),
      local_builder_(config_.local_graph),
      gains_(config_.gain),
      confidence_(config_.confidence),
      detector_(config_.deployment),
      global_(config_.global_graph) {
  config_.validate();
}

IndexedGraph HierarchicalPlanner::buildPathways(const IndexedGraph& local,
                                                const std::vector<std::size_t>& frontiers,
                                                const TerrainMap* terrain,
                                                const VolumetricMap& volume,
                                                std::vector<std::size_t>* pw_frontiers) {
  const ShortestPathTree tree = shortestPaths(local.graph, 0);
  IndexedGraph pw;
  std::unordered_map<std::size_t, std::size_t> to_pw;
  std::unordered_set<std::uint64_t> edges;
  auto pairKey = [](std::size_t a, std::size_t b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
  };
  auto pwIndex = [&](std::size_t v) {
    const auto it = to_pw.find(v);
    if (it != to_pw.end()) return it->second;
    const std::size_t k = pw.addNode(local.nodes[v]);
    to_pw.emplace(v, k);
    return k;
  };
  pwIndex(0);  // the root stays index 0
  for (std::size_t f : frontiers) {
    const auto path = tree.pathTo(f);
    for (std::size_t i = 1; i < path.size(); ++i) {
      const std::size_t a = pwIndex(path[i - 1]), b = pwIndex(path[i]);
      if (edges.insert(pairKey(a, b)).second) {
        pw.addEdge(a, b,
                   local_builder_.edgeWeight(pw.nodes[a].position, pw.nodes[b].position, terrain));
      }
    }
    pw_frontiers->push_back(pwIndex(f));
  }
  // Refined edges: shortcuts between path nodes, re-checked against the map.
  std::vector<Vec3d> positions;
  for (const auto& n : pw.nodes) positions.push_back(n.position);
  const PointIndex index(positions);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    for (std::size_t j : index.radiusSearch(positions[i], config_.shortcut_radius_m, 32)) {
      if (j == i || !edges.insert(pairKey(i, j)).second) continue;
      if (local_builder_.edgeAllowed(positions[i], positions[j], terrain, volume)) {
        pw.addEdge(i, j, local_builder_.edgeWeight(positions[i], positions[j], terrain));
      }
    }
  }
  return pw;
}

std::size_t HierarchicalPlanner::PoseKeyHash::operator()(const PoseKey& k) const {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL;
  for (const std::uint64_t v : {k.x, k.y, k.z, k.yaw}) h = (h ^ v) * 0xff51afd7ed558ccdULL;
  return static_cast<std::size_t>(h ^ (h >> 32));
}

HierarchicalPlanner::FootprintTrav HierarchicalPlanner::footprintTrav(const PlanarPose& pose,
                                                                      const TerrainMap& terrain,
                                                                      const VolumetricMap& volume) {
  const auto bits = [](double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
  };
  const PoseKey key{bits(pose.position.x()), bits(pose.position.y()), bits(pose.position.z()),
                    bits(pose.yaw)};
  const auto it = footprint_memo_.find(key);
  if (it != footprint_memo_.end()) return it->second;
  const FootprintStats g =
      terrain.geometricFootprint(pose, config_.footprint_length_m, config_.footprint_width_m);
  const FootprintTrav t{
      g.trav_avg,
      volume.semanticFootprint(pose, config_.footprint_length_m, config_.footprint_width_m)
          .trav_avg,
      g.unknown_fraction};
  footprint_memo_.emplace(key, t);
  return t;
}

void HierarchicalPlanner::evaluatePath(EvaluatedPath* path, const TerrainMap* terrain,
                                       const VolumetricMap& volume, IndexedGraph* candidate,
                                       const std::vector<std::size_t>& candidate_index) {
  const std::size_t n = path->positions.size();
  const bool ground = config_.mode == PlannerMode::kGround;
  if (ground) {
    // The observed-floor rule: where the floor under the path (and its last footprint) ends, how
    // far the robot may be sent, and the node whose footprint reaches that end.
    const FloorRuleConfig& fr = config_.floor_rule;
    path->floor_end = floorEndAlong(path->positions, *terrain, fr);
    path->drivable_m = drivableLength(path->floor_end, fr);
    double along = 0.0;
    for (std::size_t k = 0; k < n && std::isfinite(path->floor_end.at_m); ++k) {
      if (k > 0) along += (path->positions[k] - path->positions[k - 1]).norm();
      if (along + fr.reach_ahead_m >= path->floor_end.at_m) {
        path->floor_barrier = k;
        break;
      }
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    GraphNode& node = candidate->nodes[candidate_index[k]];
    // The footprint is yawed along the path (towards the next node; the last keeps the heading).
    Vec3d d = Vec3d::UnitX();
    if (k + 1 < n) {
      d = path->positions[k + 1] - path->positions[k];
    } else if (n > 1) {
      d = path->positions[k] - path->positions[k - 1];
    }
    node.yaw = std::atan2(d.y(), d.x());
    double c;
    if (ground) {
      const FootprintTrav t = footprintTrav(PlanarPose{node.position, node.yaw}, *terrain, volume);
      node.trav_geometric = t.geometric;
      node.trav_semantic = t.semantic;
      // A floor that ends at an observed drop or rise is a barrier exactly like stairs: T^g 0.
      if (k == path->floor_barrier && path->floor_end.observed()) node.trav_geometric = 0.0f;
      // So is the end of a path whose frontier is an opening overhead: the ground robot's
      // exploration ends under it (its view there is level), the aerial robot's begins.
      if (k + 1 == n && overhead_only_.count(node.id.value()) > 0) {
        path->overhead_barrier = k;
        node.trav_geometric = 0.0f;
      }
      c = confidence_.nodeConfidence(node.trav_geometric, node.trav_semantic, node.volumetric_gain);
      path->terrain_unknown_fraction.push_back(t.geometric_unknown);
    } else {
      c = confidence_.nodeConfidence(1.0, 1.0, node.volumetric_gain);  // flight ignores terrain
    }
    node.confidence = static_cast<float>(c);
    path->node_confidence.push_back(c);
  }
  path->confidence = ground ? confidence_.pathConfidence(path->node_confidence)
                            : PathConfidence{1.0, false, PathConfidence::kNone, 1.0};
}

void HierarchicalPlanner::updateGlobalGraph(const PlanarPose& robot, const TerrainMap* terrain,
                                            const VolumetricMap& volume,
                                            const ShortestPathTree& local_tree, PlanResult* r) {
  global_.addRobotPosition(robot.position, &next_node_id_);
  global_.revalidate([&](const GraphNode& n) {
    return insideAny(keepOuts(), n.position) ? -std::numeric_limits<double>::infinity()
                                             : nodeGain(n, terrain, volume);
  });
  // Each local frontier with the local graph's route to it: a frontier far down a tunnel stays
  // reachable after the robot has driven elsewhere. One the local graph does not reach is kept
  // only near the trajectory (GlobalGraph::addFrontiers).
  std::vector<GraphNode> frontiers;
  std::vector<std::vector<GraphNode>> routes;
  for (std::size_t i = 1; i < r->local.nodes.size(); ++i) {
    const GraphNode& n = r->local.nodes[i];
    if (!n.is_frontier) continue;
    frontiers.push_back(n);
    routes.emplace_back();
    if (!local_tree.reachable(i)) continue;
    const std::vector<std::size_t> path = local_tree.pathTo(i);
    for (std::size_t k = 0; k + 1 < path.size(); ++k)
      routes.back().push_back(r->local.nodes[path[k]]);
  }
  global_.addFrontiers(frontiers, routes);
  switch (r->decision.decision) {
    case Decision::kExplore:
      r->status = PlannerStatus::kExploring;
      break;
    case Decision::kDeploy:
      r->status = PlannerStatus::kDeployment;
      break;
    case Decision::kNoPath:
      // The drone's way to its trajectory is checked in 3D (from a loft the nearest trajectory
      // node is down the shaft, past its rim); the ground's repositioning path is checked by
      // the observed-floor rule below.
      r->repositioning = global_.repositioningPath(
          robot.position, config_.deployment.w_length, nullptr, detector_.commitment(),
          config_.mode == PlannerMode::kAerial
              ? GlobalGraph::JoinRule([&](const Vec3d& from, const Vec3d& to) {
                  return local_builder_.rootEdgeAllowed(from, to, nullptr, volume);
                })
              : GlobalGraph::JoinRule());
      // Stay with this target next cycle too, unless a local path leads on near it.
      detector_.commitTo(r->repositioning ? std::optional<Vec3d>(r->repositioning->back())
                                          : std::nullopt);
      // The observed-floor rule holds for a repositioning too: it is driven as far as the terrain
      // map has observed its floor, and planned on from there.
      if (r->repositioning && config_.mode == PlannerMode::kGround && terrain != nullptr) {
        const FloorEnd end = floorEndAlong(*r->repositioning, *terrain, config_.floor_rule);
        r->repositioning->resize(
            std::min(r->repositioning->size(),
                     drivableNodes(*r->repositioning, drivableLength(end, config_.floor_rule))));
      }
      r->status = r->repositioning ? PlannerStatus::kRepositioning : PlannerStatus::kComplete;
      break;
  }
}

void HierarchicalPlanner::addKeepOut(const KeepOut& zone) {
  std::vector<KeepOut> zones = local_builder_.keepOuts();
  if (zones.size() >= kMaxKeepOuts) zones.erase(zones.begin());
  zones.push_back(zone);
  local_builder_.setKeepOuts(std::move(zones));
}

std::size_t HierarchicalPlanner::seedGlobalGraph(const NavigationGraph& unified) {
  for (const GraphNode& n : unified.nodes) {
    next_node_id_ = std::max<std::uint64_t>(next_node_id_, n.id.value() + 1);
  }
  return global_.seed(unified);
}

std::optional<NavigationGraph> HierarchicalPlanner::unifiedGraph(const PlanResult& result,
                                                                 const Header& header) const {
  if (result.decision.decision != Decision::kDeploy ||
      result.decision.path_index >= result.paths.size()) {
    return std::nullopt;
  }
  return buildUnifiedGraph(result.paths[result.decision.path_index], global_, header);
}

EvaluatedPath HierarchicalPlanner::buildCandidate(const std::vector<std::size_t>& path,
                                                  const IndexedGraph& pathways,
                                                  const TerrainMap* terrain,
                                                  const VolumetricMap& volume,
                                                  const CandidateBuild& out) {
  IndexedGraph& candidate = *out.graph;
  EvaluatedPath ep;
  std::vector<std::size_t> c_index;
  auto append = [&](std::size_t c) {
    const GraphNode& node = candidate.nodes[c];
    if (!c_index.empty()) {
      const std::size_t a = c_index.back();
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, c)) << 32) | std::max(a, c);
      if (out.edges->insert(key).second) candidate.addEdge(a, c);
    }
    c_index.push_back(c);
    ep.node_ids.push_back(node.id);
    ep.positions.push_back(node.position);
    ep.node_gain.push_back(node.volumetric_gain);
    ep.is_frontier.push_back(node.is_frontier);
  };
  for (std::size_t k = 0; k < path.size(); ++k) {
    const GraphNode& pw_node = pathways.nodes[path[k]];
    if (k > 0) {
      // Long (refined) edges get intermediate nodes so that no stretch of terrain between two
      // footprints goes unevaluated (paper eq. 6 is evaluated per node).
      const Vec3d a = pathways.nodes[path[k - 1]].position, b = pw_node.position;
      const int pieces = static_cast<int>(std::ceil((b - a).norm() / config_.eval_spacing_m));
      for (int i = 1; i < pieces; ++i) {
        GraphNode mid;
        mid.id = NodeId(next_node_id_++);
        mid.position = a + (b - a) * (static_cast<double>(i) / pieces);
        mid.yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
        mid.volumetric_gain = static_cast<float>(gains_.gain(mid.position, mid.yaw, volume));
        append(candidate.addNode(mid));
      }
    }
    auto it = out.to_c->find(path[k]);
    if (it == out.to_c->end()) it = out.to_c->emplace(path[k], candidate.addNode(pw_node)).first;
    append(it->second);
  }
  ep.length_m = 0.0;  // metres driven (the searches' weights also count floor steps)
  for (std::size_t k = 1; k < ep.positions.size(); ++k) {
    ep.length_m += (ep.positions[k] - ep.positions[k - 1]).norm();
  }
  evaluatePath(&ep, terrain, volume, &candidate, c_index);
  return ep;
}

double HierarchicalPlanner::edgeViewGain(const GraphNode& node, const TerrainMap& terrain,
                                         const VolumetricMap& volume) {
  const double run = config_.beyond_floor_ahead_m;
  if (!(run > 0.0)) return -std::numeric_limits<double>::infinity();
  const Vec3d ahead = node.position + run * Vec3d(std::cos(node.yaw), std::sin(node.yaw), 0.0);
  const Vec3d& p = node.position;
  const std::optional<double> here = terrain.groundHeight(p.x(), p.y(), p.z());
  if (!here) return -std::numeric_limits<double>::infinity();  // not on observed floor
  const std::optional<double> there = terrain.groundHeight(ahead.x(), ahead.y(), ahead.z());
  // An edge: floor more than a step lower ahead, or none where the map covers (outside its
  // window the floor is merely not mapped yet).
  if (there ? *here - *there <= config_.floor_rule.max_step_m
            : !terrain.covers(ahead.x(), ahead.y())) {
    return -std::numeric_limits<double>::infinity();
  }
  // The aerial robot can hover there only in observed free space (not in a wall's rock).
  if (!volume.isFree(ahead, config_.local_graph.collision_radius_m)) {
    return -std::numeric_limits<double>::infinity();
  }
  return gains_.gain(ahead, node.yaw, volume, config_.beyond_floor_pitch_rad);
}

double HierarchicalPlanner::overheadViewGain(const GraphNode& node, const VolumetricMap& volume) {
  const std::optional<OverheadOpening> opening =
      overheadOpening(node.position, volume, config_.overhead);
  if (!opening) return -std::numeric_limits<double>::infinity();
  // The aerial robot's sensor at the opening's mouth (the ceiling's height around), pitched up.
  const Vec3d mouth(node.position.x(), node.position.y(),
                    opening->ceiling_m - gains_.config().sensor_height_m);
  return gains_.gain(mouth, node.yaw, volume, -M_PI / 2);
}

double HierarchicalPlanner::nodeGain(const GraphNode& node, const TerrainMap* terrain,
                                     const VolumetricMap& volume, bool* overhead_only) {
  if (overhead_only != nullptr) *overhead_only = false;
  const double view = gains_.gain(node.position, node.yaw, volume);
  if (config_.mode != PlannerMode::kGround || terrain == nullptr) return view;
  const double ground = std::max(view, edgeViewGain(node, *terrain, volume));
  if (gains_.isFrontier(ground)) return ground;  // the ground robot's own look still pays
  const double up = overheadViewGain(node, volume);
  if (!(up > ground)) return ground;
  if (overhead_only != nullptr) *overhead_only = gains_.isFrontier(up);
  return up;
}

ShortestPathTree HierarchicalPlanner::localFrontiers(const TerrainMap* terrain,
                                                     const VolumetricMap& volume, PlanResult* r,
                                                     std::vector<std::size_t>* frontiers) {
  const ScopedTimer gain_timer(nullptr);
  overhead_only_.clear();
  for (std::size_t i = 0; i < r->local.nodes.size(); ++i) {
    GraphNode& node = r->local.nodes[i];
    bool overhead_only = false;
    node.volumetric_gain =
        static_cast<float>(i == 0 ? gains_.gain(node.position, node.yaw, volume)
                                  : nodeGain(node, terrain, volume, &overhead_only));
    node.is_frontier = i != 0 && gains_.isFrontier(node.volumetric_gain);
    if (node.is_frontier && overhead_only) overhead_only_.insert(node.id.value());
  }
  r->timing.gains_s = secondsSince(gain_timer);

  const ScopedTimer dijkstra_timer(nullptr);
  ShortestPathTree tree = shortestPaths(r->local.graph, 0);
  const auto reachableFrontiers = [&] {
    frontiers->clear();
    for (std::size_t i = 1; i < r->local.nodes.size(); ++i) {
      if (r->local.nodes[i].is_frontier && tree.reachable(i)) frontiers->push_back(i);
    }
  };
  reachableFrontiers();
  // A root whose edges lead to no frontier while G_L has some reaches further: its nearest nodes
  // may all lie on one side (a tunnel's closed end behind the robot at the start), the way on
  // past the ring of floor its LiDAR has not seen.
  if (frontiers->empty() && config_.mode == PlannerMode::kGround &&
      std::any_of(r->local.nodes.begin(), r->local.nodes.end(),
                  [](const GraphNode& n) { return n.is_frontier; }) &&
      local_builder_.reachFurtherFromRoot(&r->local, terrain, volume) > 0) {
    tree = shortestPaths(r->local.graph, 0);
    reachableFrontiers();
  }
  r->frontier_count = frontiers->size();
  std::stable_sort(frontiers->begin(), frontiers->end(), [&](std::size_t a, std::size_t b) {
    return r->local.nodes[a].volumetric_gain > r->local.nodes[b].volumetric_gain;
  });
  if (frontiers->size() > static_cast<std::size_t>(config_.max_frontier_paths)) {
    frontiers->resize(config_.max_frontier_paths);
  }
  r->timing.dijkstra_s = secondsSince(dijkstra_timer);
  return tree;
}

void HierarchicalPlanner::candidatePaths(const std::vector<std::size_t>& frontiers,
                                         const TerrainMap* terrain, const VolumetricMap& volume,
                                         PlanResult* r) {
  const ScopedTimer pw_timer(nullptr);
  std::vector<std::size_t> pw_frontiers;
  r->pathways = buildPathways(r->local, frontiers, terrain, volume, &pw_frontiers);
  const ShortestPathTree pw_tree = shortestPaths(r->pathways.graph, 0);
  std::vector<std::vector<std::size_t>> pw_paths;
  std::vector<Path3d> shapes;
  std::vector<double> scores;
  for (std::size_t f : pw_frontiers) {
    auto path = pw_tree.pathTo(f);
    if (path.size() < 2) continue;
    Path3d shape;
    for (std::size_t v : path) shape.push_back(r->pathways.nodes[v].position);
    scores.push_back(r->pathways.nodes[f].volumetric_gain -
                     config_.deployment.w_length * pw_tree.distance[f]);
    shapes.push_back(std::move(shape));
    pw_paths.push_back(std::move(path));
  }
  r->timing.pathways_s = secondsSince(pw_timer);

  const ScopedTimer cluster_timer(nullptr);
  const auto clusters = clusterPaths(shapes, scores, config_.clustering);
  r->timing.clustering_s = secondsSince(cluster_timer);

  const ScopedTimer confidence_timer(nullptr);
  std::unordered_map<std::size_t, std::size_t> to_c;  // G_PW index → G_C index
  std::unordered_set<std::uint64_t> c_edges;
  for (const auto& cluster : clusters) {
    // The best-scoring path represents its cluster unless it is penalized and a lower-scoring
    // member (same route, DTW) is not: members are tried on a scratch graph, best score first.
    std::size_t chosen = cluster.representative;
    const std::size_t tries =
        std::min(cluster.members.size(), static_cast<std::size_t>(config_.max_members_evaluated));
    if (config_.mode == PlannerMode::kGround && tries > 1) {
      for (std::size_t m = 0; m < tries; ++m) {
        const std::size_t k = cluster.members[m];
        IndexedGraph scratch;
        std::unordered_map<std::size_t, std::size_t> scratch_to_c;
        std::unordered_set<std::uint64_t> scratch_edges;
        const EvaluatedPath trial =
            buildCandidate(pw_paths[k], r->pathways, terrain, volume,
                           CandidateBuild{&scratch, &scratch_to_c, &scratch_edges});
        if (!trial.confidence.penalized) {
          chosen = k;
          break;
        }
      }
    }
    r->paths.push_back(buildCandidate(pw_paths[chosen], r->pathways, terrain, volume,
                                      CandidateBuild{&r->candidate, &to_c, &c_edges}));
  }
  r->timing.confidence_s = secondsSince(confidence_timer);
}

void HierarchicalPlanner::decide(PlanResult* r) {
  r->decision = detector_.update(r->paths);
  if (r->decision.held && detector_.heldPath() != nullptr) {
    r->paths.push_back(*detector_.heldPath());  // the deployment in force, from an earlier cycle
    r->decision.path_index = r->paths.size() - 1;
  }
  if (r->decision.decision != Decision::kDeploy) {
    zone_id_.reset();
    return;
  }
  if (!zone_id_) zone_id_ = ZoneId(next_zone_id_++);
  const EvaluatedPath& p = r->paths[r->decision.path_index];
  DeploymentZone zone;
  zone.id = *zone_id_;
  zone.position = p.positions[r->decision.barrier_index];
  const std::size_t next = std::min(r->decision.barrier_index + 1, p.positions.size() - 1);
  const Vec3d d = p.positions[next] - p.positions[r->decision.barrier_index];
  zone.orientation = Quatd(
      Eigen::AngleAxisd(d.head<2>().norm() > 0 ? std::atan2(d.y(), d.x()) : 0.0, Vec3d::UnitZ()));
  zone.path_confidence = static_cast<float>(p.confidence.confidence);
  zone.frontier_ids = r->decision.frontiers_beyond;
  zone.reason = r->decision.reason;
  r->deployment = zone;
}

PlanResult HierarchicalPlanner::plan(const PlanarPose& robot, const TerrainMap* terrain,
                                     const VolumetricMap& volume) {
  const ScopedTimer total(nullptr);
  footprint_memo_.clear();  // the maps may have changed since the last cycle
  PlanResult r;
  const TerrainMap* ground_terrain = config_.mode == PlannerMode::kGround ? terrain : nullptr;
  ScopedTimer stage(nullptr);
  r.local = local_builder_.build(robot, ground_terrain, volume, &next_node_id_);
  r.timing.local_graph_s = secondsSince(stage);
  std::vector<std::size_t> frontiers;
  const ShortestPathTree tree = localFrontiers(terrain, volume, &r, &frontiers);
  candidatePaths(frontiers, terrain, volume, &r);
  decide(&r);
  updateGlobalGraph(robot, ground_terrain, volume, tree, &r);
  r.timing.total_s = secondsSince(total);
  return r;
}

}  // namespace me
