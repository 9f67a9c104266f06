#include "marsupial_explorer/planning/unified_graph.h"

#include <limits>
#include <set>
#include <stdexcept>
#include <unordered_set>

namespace me {

NavigationGraph buildUnifiedGraph(const EvaluatedPath& path, const GlobalGraph& global,
                                  const Header& header) {
  if (path.node_ids.empty() || path.positions.size() != path.node_ids.size()) {
    throw std::invalid_argument("buildUnifiedGraph: the deployment path is empty or inconsistent");
  }
  NavigationGraph g;
  g.header = header;
  g.level = GraphLevel::kUnified;
  std::unordered_set<NodeId> ids;
  auto add = [&](const GraphNode& n) {
    if (ids.insert(n.id).second) g.nodes.push_back(n);
  };
  // The path's nodes may also be global nodes: each undirected pair once (the first kept), as
  // validateHandoff requires.
  std::set<std::pair<std::uint64_t, std::uint64_t>> pairs;
  auto link = [&](NodeId a, NodeId b, double length_m) {
    if (pairs.insert(undirectedEdgeKey(a, b)).second) {
      g.edges.push_back({a, b, static_cast<float>(length_m)});
    }
  };
  for (std::size_t k = 0; k < path.node_ids.size(); ++k) {
    GraphNode n;
    n.id = path.node_ids[k];
    n.position = path.positions[k];
    if (k < path.node_gain.size()) n.volumetric_gain = static_cast<float>(path.node_gain[k]);
    if (k < path.node_confidence.size()) n.confidence = static_cast<float>(path.node_confidence[k]);
    n.is_frontier = k < path.is_frontier.size() && path.is_frontier[k];
    add(n);
    if (k > 0) {
      link(path.node_ids[k - 1], path.node_ids[k],
           (path.positions[k] - path.positions[k - 1]).norm());
    }
  }
  const IndexedGraph global_graph = global.graph();
  for (const auto& n : global_graph.nodes) add(n);
  for (const auto& e : global_graph.graph.edges()) {
    link(global_graph.nodes[e.a].id, global_graph.nodes[e.b].id, e.weight);
  }
  // Join the path's root to the nearest trajectory node so the whole graph is connected.
  const auto& traj = global.trajectory();
  double best = std::numeric_limits<double>::infinity();
  const GraphNode* nearest = nullptr;
  for (const auto& t : traj) {
    const double d = (t.position - path.positions.front()).norm();
    if (d < best && t.id != path.node_ids.front()) {
      best = d;
      nearest = &t;
    }
  }
  if (nearest) link(path.node_ids.front(), nearest->id, best);
  return g;
}

}  // namespace me
