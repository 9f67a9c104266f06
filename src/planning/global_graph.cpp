#include "marsupial_explorer/planning/global_graph.h"

#include "marsupial_explorer/common/config_check.h"

#include <algorithm>
#include <limits>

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

void GlobalGraph::addFrontiers(const std::vector<GraphNode>& frontiers) {
  for (const GraphNode& f : frontiers) {
    const auto near = nearestTrajectoryNode(f.position);
    if (!near || (trajectory_[*near].position - f.position).norm() > config_.link_radius_m) {
      continue;
    }
    auto same = std::find_if(frontiers_.begin(), frontiers_.end(), [&](const GraphNode& k) {
      return (k.position - f.position).norm() < config_.frontier_merge_radius_m;
    });
    if (same == frontiers_.end()) {
      frontiers_.push_back(f);
      frontiers_.back().is_frontier = true;
    } else if (f.volumetric_gain > same->volumetric_gain) {
      *same = f;
      same->is_frontier = true;
    }
  }
  if (frontiers_.size() > config_.max_frontiers) {
    std::sort(frontiers_.begin(), frontiers_.end(), [](const GraphNode& a, const GraphNode& b) {
      return a.volumetric_gain > b.volumetric_gain;
    });
    frontiers_.resize(config_.max_frontiers);
  }
}

std::size_t GlobalGraph::revalidate(const std::function<double(const GraphNode&)>& gain) {
  const std::size_t before = frontiers_.size();
  for (auto& f : frontiers_) f.volumetric_gain = static_cast<float>(gain(f));
  frontiers_.erase(
      std::remove_if(frontiers_.begin(), frontiers_.end(),
                     [&](const GraphNode& f) { return !(f.volumetric_gain > config_.phi_min); }),
      frontiers_.end());
  return before - frontiers_.size();
}

IndexedGraph GlobalGraph::graph() const {
  IndexedGraph g;
  for (const auto& t : trajectory_) {
    const std::size_t i = g.addNode(t);
    if (i > 0) g.addEdge(i - 1, i);
  }
  for (const auto& f : frontiers_) {
    const std::size_t i = g.addNode(f);
    const auto near = nearestTrajectoryNode(f.position);
    if (near) g.addEdge(*near, i);
  }
  return g;
}

std::optional<Path3d> GlobalGraph::repositioningPath(const Vec3d& from, double w_length,
                                                     std::vector<NodeId>* node_ids,
                                                     const GoalCommitment& commitment) const {
  const auto nearest = nearestTrajectoryNode(from);
  if (!nearest || frontiers_.empty()) return std::nullopt;
  IndexedGraph g = graph();
  // The robot joins every trajectory node about as near as the nearest one, so the way out does
  // not first go back to whichever node happens to be nearest (which changes as it moves).
  const double join_m =
      (trajectory_[*nearest].position - from).norm() + 2.0 * config_.trajectory_spacing_m;
  const std::size_t frontier_end = g.nodes.size();
  GraphNode start;
  start.position = from;
  const std::size_t s = g.addNode(start);
  for (std::size_t i = 0; i < trajectory_.size(); ++i) {
    if ((trajectory_[i].position - from).norm() <= join_m) g.addEdge(s, i);
  }
  const ShortestPathTree tree = shortestPaths(g.graph, s);
  std::optional<std::size_t> best;
  double best_u = -std::numeric_limits<double>::infinity();
  for (std::size_t i = trajectory_.size(); i < frontier_end; ++i) {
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
