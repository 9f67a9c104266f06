#include "marsupial_explorer/planning/local_graph.h"

#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/planning/point_index.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

namespace me {

void LocalGraphConfig::validate() const {
  check(half_extent_xy_m, GT, 0.0, "half_extent_xy_m");
  check(half_extent_z_m, GT, 0.0, "half_extent_z_m");
  check(max_nodes, GT, 0, "max_nodes");
  check(attempts_per_node, GE, 1, "attempts_per_node");
  check(min_node_spacing_m, GT, 0.0, "min_node_spacing_m");
  check(neighbour_radius_m, GT, min_node_spacing_m, "neighbour_radius_m");
  check(root_neighbour_radius_m, GE, neighbour_radius_m, "root_neighbour_radius_m");
  if (sample_lattice_m != 0.0) check(sample_lattice_m, GT, min_node_spacing_m, "sample_lattice_m");
  check(max_neighbours, GE, 1, "max_neighbours");
  check(passage_width_m, GE, 0.0, "passage_width_m");
  check(collision_radius_m, GT, 0.0, "collision_radius_m");
  check(node_height_m, GT, 0.0, "node_height_m");
  checkInRange(max_edge_slope_rad, 0.0, M_PI / 2, "max_edge_slope_rad");
  check(floor.radius_m, GE, 0.0, "floor_radius_m");
  check(floor.max_rise_m, GT, 0.0, "floor_max_rise_m");
  checkInRange(floor.min_trav, 0.0, 1.0, "floor_min_trav");
  check(floor_step_m, GT, 0.0, "floor_step_m");
  check(step_edge_cost, GE, 1.0, "step_edge_cost");
}

LocalGraphBuilder::LocalGraphBuilder(const LocalGraphConfig& config)
    : config_(config), rng_(config.seed) {
  config_.validate();
}

bool LocalGraphBuilder::sample(const PlanarPose& robot, const TerrainMap* terrain,
                               const VolumetricMap& volume, Vec3d* out) {
  std::uniform_real_distribution<double> uxy(-config_.half_extent_xy_m, config_.half_extent_xy_m);
  std::uniform_real_distribution<double> uz(-config_.half_extent_z_m, config_.half_extent_z_m);
  Vec3d p = robot.position + Vec3d(uxy(rng_), uxy(rng_), uz(rng_));
  if (config_.sample_lattice_m > 0.0) {
    const double s = config_.sample_lattice_m;
    p.x() = std::round(p.x() / s) * s;
    p.y() = std::round(p.y() / s) * s;
    if (config_.mode == PlannerMode::kAerial) p.z() = std::round(p.z() / s) * s;
  }
  if (config_.mode == PlannerMode::kGround) {
    // A random height hint samples every level (tunnel floor, stairs, a gallery above).
    auto ground = terrain->groundHeight(p.x(), p.y(), p.z());
    if (!ground) ground = volume.surfaceHeight(p.x(), p.y(), p.z());  // beyond the terrain map
    if (!ground || std::abs(*ground - robot.position.z()) > config_.half_extent_z_m) return false;
    *out = Vec3d(p.x(), p.y(), *ground + config_.node_height_m);
  } else {
    *out = p;
  }
  return !insideAny(keep_outs_, *out) && volume.isFree(*out, config_.collision_radius_m);
}

bool LocalGraphBuilder::edgeAllowed(const Vec3d& a, const Vec3d& b, const TerrainMap* terrain,
                                    const VolumetricMap& volume) const {
  return !crossesAny(keep_outs_, a, b) && floorClear(a, b, terrain, false) &&
         edgeClear(a, b, volume);
}

bool LocalGraphBuilder::floorClear(const Vec3d& a, const Vec3d& b, const TerrainMap* terrain,
                                   bool from_root) const {
  if (config_.mode != PlannerMode::kGround || terrain == nullptr || config_.floor.radius_m <= 0.0) {
    return true;
  }
  const Vec3d down(0.0, 0.0, config_.node_height_m);
  return !terrain->floorObstructed(a - down, b - down, config_.floor, from_root);
}

double LocalGraphBuilder::edgeWeight(const Vec3d& a, const Vec3d& b,
                                     const TerrainMap* terrain) const {
  const double length = (b - a).norm();
  if (config_.mode != PlannerMode::kGround || terrain == nullptr || config_.step_edge_cost <= 1.0) {
    return length;
  }
  // The floor along the edge every 5 cm; unknown samples are skipped (the observed-floor rule
  // judges unknown floor on the paths).
  constexpr double kStep = 0.05;
  const int pieces = std::max(1, static_cast<int>(std::ceil((b - a).head<2>().norm() / kStep)));
  std::optional<double> last;
  for (int i = 0; i <= pieces; ++i) {
    const Vec3d p = a + (b - a) * (static_cast<double>(i) / pieces);
    const std::optional<double> h = terrain->groundHeight(p.x(), p.y(), p.z());
    if (!h) continue;
    if (last && std::abs(*h - *last) > config_.floor_step_m) return length * config_.step_edge_cost;
    last = h;
  }
  return length;
}

bool LocalGraphBuilder::edgeClear(const Vec3d& a, const Vec3d& b,
                                  const VolumetricMap& volume) const {
  if (config_.mode == PlannerMode::kGround) {
    const double run = (b - a).head<2>().norm();
    if (std::atan2(std::abs(b.z() - a.z()), run) > config_.max_edge_slope_rad) return false;
  }
  return volume.isSegmentFree(a, b, config_.collision_radius_m);
}

bool LocalGraphBuilder::rootEdgeAllowed(const Vec3d& root, const Vec3d& b,
                                        const TerrainMap* terrain,
                                        const VolumetricMap& volume) const {
  // A keep-out the robot already stands in does not hold it there; the others do.
  for (const KeepOut& k : keep_outs_) {
    if (!k.contains(root) && k.intersects(root, b)) return false;
  }
  if (!floorClear(root, b, terrain, true)) return false;
  if (edgeClear(root, b, volume)) return true;
  const double r = config_.collision_radius_m;
  // The root is clear: the edge itself collides. Otherwise (the robot was pushed or turned into a
  // tight spot) an edge that is clear once the robot is one radius out of it is a way out; without
  // it the graph has no edge at the root and the robot never moves again.
  if (volume.isSegmentFree(root, root, r)) return false;
  const Vec3d d = b - root;
  const double len = d.norm();
  if (!(len > r)) return false;
  const Vec3d out = root + d * (r / len);
  return volume.isSegmentFree(root, out, 0.5 * r) && edgeClear(out, b, volume);
}

// Spacing test on a hash grid of cell = spacing: only the 27 neighbouring cells are checked.
class LocalGraphBuilder::SpacingGrid {
 public:
  explicit SpacingGrid(double cell) : cell_(cell) {}
  void add(const Vec3d& p, std::size_t index) { buckets_.emplace(key(p), index); }
  bool tooClose(const Vec3d& p, const std::vector<GraphNode>& nodes) const {
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto range = buckets_.equal_range(key(p + cell_ * Vec3d(dx, dy, dz)));
          for (auto it = range.first; it != range.second; ++it) {
            if ((nodes[it->second].position - p).norm() < cell_) return true;
          }
        }
    return false;
  }

 private:
  std::uint64_t key(const Vec3d& p) const {
    const Eigen::Vector3i k = (p / cell_).array().floor().cast<int>();
    return (static_cast<std::uint64_t>(k.x() & 0x1FFFFF) << 42) |
           (static_cast<std::uint64_t>(k.y() & 0x1FFFFF) << 21) |
           static_cast<std::uint64_t>(k.z() & 0x1FFFFF);
  }
  double cell_;
  std::unordered_multimap<std::uint64_t, std::size_t> buckets_;
};

void LocalGraphBuilder::followPassages(const PlanarPose& robot, const VolumetricMap& volume,
                                       const SpacingGrid& spacing, IndexedGraph* g,
                                       const std::function<void(const Vec3d&)>& add) {
  const double width = config_.passage_width_m;
  if (!(width > 0.0)) return;
  const double step =
      config_.sample_lattice_m > 0.0 ? config_.sample_lattice_m : config_.min_node_spacing_m * 1.25;
  const double r = config_.collision_radius_m;
  const Vec3d extent(config_.half_extent_xy_m, config_.half_extent_xy_m, config_.half_extent_z_m);
  const auto inBox = [&](const Vec3d& p) {
    return ((p - robot.position).cwiseAbs() - extent).maxCoeff() <= 1e-9;
  };
  // The free span of the body's centre through p along axis b, counted in steps up to `width`;
  // free at both ends of a `width` centred on p reads as wide (two tests where space is open).
  const auto span = [&](const Vec3d& p, int b) {
    const Vec3d e = 0.5 * width * Vec3d::Unit(b);
    if (volume.isFree(p + e, r) && volume.isFree(p - e, r)) return width;
    double s = 0.0;
    for (const double sign : {1.0, -1.0}) {
      for (int k = 1; s < width; ++k) {
        if (!volume.isFree(p + sign * k * step * Vec3d::Unit(b), r)) break;
        s += step;
      }
    }
    return s;
  };
  const std::size_t sampled = g->nodes.size();  // the walks' own nodes are not walked from
  for (std::size_t i = 1; i < sampled; ++i) {
    const Vec3d p = g->nodes[i].position;
    // Narrow along an axis: its free span is under `width` (the first wide one ends the test).
    std::array<bool, 3> narrow{false, false, false};
    int n_narrow = 0;
    for (int b = 0; b < 3 && n_narrow >= b - 1; ++b) n_narrow += narrow[b] = span(p, b) < width;
    if (n_narrow < 2) continue;
    for (int a = 0; a < 3; ++a) {
      // A passage along axis a: narrow along both other axes.
      if (!narrow[(a + 1) % 3] || !narrow[(a + 2) % 3]) continue;
      for (const double sign : {1.0, -1.0}) {
        for (Vec3d q = p + sign * step * Vec3d::Unit(a); inBox(q);
             q += sign * step * Vec3d::Unit(a)) {
          if (static_cast<int>(g->nodes.size()) > config_.max_nodes) return;
          if (insideAny(keep_outs_, q) || !volume.isFree(q, r)) break;
          if (!spacing.tooClose(q, g->nodes)) add(q);
        }
      }
    }
  }
}

IndexedGraph LocalGraphBuilder::build(const PlanarPose& robot, const TerrainMap* terrain,
                                      const VolumetricMap& volume, std::uint64_t* next_id) {
  if (config_.mode == PlannerMode::kGround && terrain == nullptr) {
    throw std::invalid_argument("LocalGraphBuilder: ground mode needs a terrain map");
  }
  IndexedGraph g;
  GraphNode root;
  root.id = NodeId((*next_id)++);
  root.position = robot.position;
  root.yaw = robot.yaw;
  if (config_.mode == PlannerMode::kGround) {
    // The root sits at node height above the terrain under the robot, like every other node.
    const auto ground = terrain->groundHeight(robot.position.x(), robot.position.y(),
                                              robot.position.z() + config_.node_height_m);
    if (ground) root.position.z() = *ground + config_.node_height_m;
  }
  g.addNode(root);

  SpacingGrid spacing(config_.min_node_spacing_m);
  spacing.add(root.position, 0);
  const auto addSample = [&](const Vec3d& p) {
    GraphNode n;
    n.id = NodeId((*next_id)++);
    n.position = p;
    n.yaw = std::atan2(p.y() - robot.position.y(), p.x() - robot.position.x());
    spacing.add(p, g.addNode(n));
  };
  const int attempts = config_.attempts_per_node * config_.max_nodes;
  for (int i = 0; i < attempts && static_cast<int>(g.nodes.size()) <= config_.max_nodes; ++i) {
    Vec3d p;
    if (!sample(robot, terrain, volume, &p) || spacing.tooClose(p, g.nodes)) continue;
    addSample(p);
  }
  if (config_.mode == PlannerMode::kAerial) followPassages(robot, volume, spacing, &g, addSample);

  std::vector<Vec3d> positions;
  positions.reserve(g.nodes.size());
  for (const auto& n : g.nodes) positions.push_back(n.position);
  const PointIndex index(positions);
  const std::size_t max_results = static_cast<std::size_t>(config_.max_neighbours) + 1;
  std::unordered_set<std::uint64_t> tried;  // undirected pairs already checked
  const auto search = [&](const Vec3d& q, double radius) {
    return config_.brute_force_neighbours
               ? bruteForceRadiusSearch(positions, q, radius, max_results)
               : index.radiusSearch(q, radius, max_results);
  };
  std::size_t root_edges = 0;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    for (std::size_t j : search(positions[i], config_.neighbour_radius_m)) {
      if (j == i) continue;
      const std::uint64_t pair =
          (static_cast<std::uint64_t>(std::min(i, j)) << 32) | std::max(i, j);
      if (!tried.insert(pair).second) continue;
      const bool allowed = i == 0   ? rootEdgeAllowed(positions[0], positions[j], terrain, volume)
                           : j == 0 ? rootEdgeAllowed(positions[0], positions[i], terrain, volume)
                                    : edgeAllowed(positions[i], positions[j], terrain, volume);
      if (!allowed) continue;
      g.addEdge(i, j, edgeWeight(positions[i], positions[j], terrain));
      root_edges += i == 0 || j == 0;
    }
  }
  // A root that none of its nearest max_neighbours joins (before the robot has moved, no node
  // stands on the floor its LiDAR has not seen around it; beside a wall, the nearest nodes' edges
  // may all graze it) reaches further: without an edge the robot cannot move at all. Otherwise
  // the root keeps the usual edges (a longer one cuts nearer to a wall beside the robot).
  if (root_edges == 0) reachFurtherFromRoot(&g, terrain, volume);
  return g;
}

std::size_t LocalGraphBuilder::reachFurtherFromRoot(IndexedGraph* g, const TerrainMap* terrain,
                                                    const VolumetricMap& volume) const {
  if (config_.mode != PlannerMode::kGround || g->nodes.empty()) return 0;
  std::unordered_set<std::size_t> joined;
  for (const WeightedGraph::Edge& e : g->graph.edges()) {
    if (e.a == 0) joined.insert(e.b);
    if (e.b == 0) joined.insert(e.a);
  }
  std::vector<Vec3d> positions;
  positions.reserve(g->nodes.size());
  for (const GraphNode& n : g->nodes) positions.push_back(n.position);
  const Vec3d& root = positions[0];
  std::size_t added = 0;
  for (std::size_t j :
       bruteForceRadiusSearch(positions, root, config_.root_neighbour_radius_m, positions.size())) {
    if (j == 0 || joined.count(j) > 0 || !rootEdgeAllowed(root, positions[j], terrain, volume)) {
      continue;
    }
    g->addEdge(0, j, edgeWeight(root, positions[j], terrain));
    ++added;
  }
  return added;
}

}  // namespace me
