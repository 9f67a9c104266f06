#include "marsupial_explorer/planning/global_graph.h"

#include "marsupial_explorer/common/config_check.h"

#include <algorithm>
#include <limits>
#include <unordered_map>
#include <unordered_set>

namespace me {

void GlobalGraphConfig::validate() const {
  check(trajectory_spacing_m, GT, 0.0, "trajectory_spacing_m");
  check(frontier_merge_radius_m, GT, 0.0, "frontier_merge_radius_m");
  check(link_radius_m, GT, 0.0, "link_radius_m");
  check(max_frontiers, GT, std::size_t{0}, "max_frontiers");
  check(phi_min, GT, -1e9, "phi_min");
}

GlobalGraph::GlobalGraph(const GlobalGraphConfig& config) : config_(config) { config_.validate(); }

void GlobalGraph::addRobotPosition(const Vec3d& p, std::uint64_t* next_id) {
  if (!p.allFinite()) return;
  if (!trajectory_.empty() &&
      (trajectory_.back().position - p).norm() < config_.trajectory_spacing_m) {
    return;
  }
  GraphNode n;
  n.id = NodeId((*next_id)++);
  n.position = p;
  trajectory_.push_back(n);
}

std::optional<std::size_t> GlobalGraph::nearestTrajectoryNode(const Vec3d& p) const {
  std::optional<std::size_t> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < trajectory_.size(); ++i) {
    const double d = (trajectory_[i].position - p).norm();
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

std::size_t GlobalGraph::seed(const NavigationGraph& unified) {
  std::vector<GraphNode> frontiers;
  for (const GraphNode& n : unified.nodes) {
    if (!n.position.allFinite()) continue;
    if (n.is_frontier) {
      frontiers.push_back(n);
    } else {
      trajectory_.push_back(n);
      trajectory_.back().is_frontier = false;
    }
  }
  const std::size_t before = frontiers_.size();
  addFrontiers(frontiers);
  return frontiers_.size() - before;
}

void GlobalGraph::addFrontiers(const std::vector<GraphNode>& frontiers,
                               const std::vector<std::vector<GraphNode>>& routes) {
  for (std::size_t i = 0; i < frontiers.size(); ++i) {
    const GraphNode& f = frontiers[i];
    if (!f.position.allFinite()) continue;
    Kept kept{f, i < routes.size() ? routes[i] : std::vector<GraphNode>{}};
    kept.node.is_frontier = true;
    for (auto& r : kept.route) r.is_frontier = false;
    const bool finite = std::all_of(kept.route.begin(), kept.route.end(),
                                    [](const GraphNode& r) { return r.position.allFinite(); });
    if (!finite) continue;
    // The way in: the route's first node (where the robot stood), or the frontier itself.
    const Vec3d& entry = kept.route.empty() ? f.position : kept.route.front().position;
    const auto near = nearestTrajectoryNode(entry);
    if (!near || (trajectory_[*near].position - entry).norm() > config_.link_radius_m) continue;
    auto same = std::find_if(frontiers_.begin(), frontiers_.end(), [&](const Kept& k) {
      return (k.node.position - f.position).norm() < config_.frontier_merge_radius_m;
    });
    if (same == frontiers_.end()) {
      frontiers_.push_back(std::move(kept));
    } else if (f.volumetric_gain > same->node.volumetric_gain) {
      *same = std::move(kept);
    }
  }
  if (frontiers_.size() > config_.max_frontiers) {
    std::stable_sort(frontiers_.begin(), frontiers_.end(), [](const Kept& a, const Kept& b) {
      return a.node.volumetric_gain > b.node.volumetric_gain;
    });
    frontiers_.resize(config_.max_frontiers);
  }
}

std::size_t GlobalGraph::revalidate(const std::function<double(const GraphNode&)>& gain) {
  const std::size_t before = frontiers_.size();
  for (auto& f : frontiers_) f.node.volumetric_gain = static_cast<float>(gain(f.node));
  frontiers_.erase(
      std::remove_if(frontiers_.begin(), frontiers_.end(),
                     [&](const Kept& f) { return !(f.node.volumetric_gain > config_.phi_min); }),
      frontiers_.end());
  return before - frontiers_.size();
}

std::vector<GraphNode> GlobalGraph::frontiers() const {
  std::vector<GraphNode> out;
  out.reserve(frontiers_.size());
  for (const auto& f : frontiers_) out.push_back(f.node);
  return out;
}

IndexedGraph GlobalGraph::graph() const { return graph(nullptr); }

IndexedGraph GlobalGraph::graph(std::vector<std::size_t>* frontier_index) const {
  IndexedGraph g;
  for (const auto& t : trajectory_) {
    const std::size_t i = g.addNode(t);
    if (i > 0) g.addEdge(i - 1, i);
  }
  // Routes found in one cycle share their first nodes (the same ids): each such node once, each
  // edge once.
  std::unordered_map<NodeId, std::size_t> route_node;
  std::unordered_set<std::uint64_t> edges;
  auto link = [&](std::size_t a, std::size_t b) {
    const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
    if (a != b && edges.insert(key).second) g.addEdge(a, b);
  };
  if (frontier_index) frontier_index->clear();
  for (const auto& f : frontiers_) {
    const Vec3d& entry = f.route.empty() ? f.node.position : f.route.front().position;
    std::optional<std::size_t> prev = nearestTrajectoryNode(entry);
    for (const GraphNode& r : f.route) {
      const auto [it, added] = route_node.emplace(r.id, g.nodes.size());
      if (added) g.addNode(r);
      if (prev) link(*prev, it->second);
      prev = it->second;
    }
    const std::size_t i = g.addNode(f.node);
    if (prev) link(*prev, i);
    if (frontier_index) frontier_index->push_back(i);
  }
  return g;
}

std::optional<Path3d> GlobalGraph::repositioningPath(const Vec3d& from, double w_length,
                                                     std::vector<NodeId>* node_ids,
                                                     const GoalCommitment& commitment,
                                                     const JoinRule& joinable) const {
  const auto nearest = nearestTrajectoryNode(from);
  if (!nearest || frontiers_.empty()) return std::nullopt;
  std::vector<std::size_t> frontier_index;
  IndexedGraph g = graph(&frontier_index);
  // The robot joins every trajectory node about as near as the nearest one, so the way out does
  // not first go back to whichever node happens to be nearest (which changes as it moves).
  const double join_m =
      (trajectory_[*nearest].position - from).norm() + 2.0 * config_.trajectory_spacing_m;
  GraphNode start;
  start.position = from;
  const std::size_t s = g.addNode(start);
  std::vector<std::size_t> near;
  for (std::size_t i = 0; i < trajectory_.size(); ++i) {
    if ((trajectory_[i].position - from).norm() <= join_m) near.push_back(i);
  }
  std::size_t joined = 0;
  for (std::size_t i : near) {
    if (joinable && !joinable(from, trajectory_[i].position)) continue;
    g.addEdge(s, i);
    ++joined;
  }
  if (joined == 0) {
    for (std::size_t i : near) g.addEdge(s, i);  // none admitted: as before, the nearest ones
  }
  const ShortestPathTree tree = shortestPaths(g.graph, s);
  std::optional<std::size_t> best;
  double best_u = -std::numeric_limits<double>::infinity();
  for (std::size_t i : frontier_index) {
    if (!tree.reachable(i)) continue;
    const double u = g.nodes[i].volumetric_gain - w_length * tree.distance[i] +
                     commitment.bonusFor(g.nodes[i].position);
    if (u > best_u) {
      best_u = u;
      best = i;
    }
  }
  if (!best) return std::nullopt;
  Path3d path;
  if (node_ids) node_ids->clear();
  for (std::size_t v : tree.pathTo(*best)) {
    path.push_back(g.nodes[v].position);
    if (node_ids && v != s) node_ids->push_back(g.nodes[v].id);
  }
  return path;
}

}  // namespace me
