#include "marsupial_explorer/common/navigation_graph.h"

#include <cmath>
#include <set>
#include <sstream>
#include <unordered_set>

namespace me {

const char* graphLevelName(GraphLevel level) {
  switch (level) {
    case GraphLevel::kLocal:
      return "LOCAL";
    case GraphLevel::kPathways:
      return "PATHWAYS";
    case GraphLevel::kCandidate:
      return "CANDIDATE";
    case GraphLevel::kUnified:
      return "UNIFIED";
    case GraphLevel::kGlobal:
      return "GLOBAL";
  }
  return "UNKNOWN";
}

GraphSummary summarizeGraph(const NavigationGraph& graph) {
  GraphSummary s;
  s.nodes = graph.nodes.size();
  s.edges = graph.edges.size();
  std::unordered_set<NodeId> ids;
  ids.reserve(graph.nodes.size());
  for (const auto& n : graph.nodes) {
    if (!ids.insert(n.id).second) ++s.duplicate_ids;
    if (!n.position.allFinite() || !std::isfinite(n.yaw)) ++s.non_finite_nodes;
    if (n.is_frontier) ++s.frontiers;
  }
  std::set<std::pair<std::uint64_t, std::uint64_t>> pairs;
  for (const auto& e : graph.edges) {
    if (!pairs.insert(undirectedEdgeKey(e.from, e.to)).second) ++s.duplicate_edges;
    if (!ids.count(e.from) || !ids.count(e.to)) ++s.dangling_edges;
    if (e.from == e.to) ++s.self_loops;
    if (!std::isfinite(e.length_m) || e.length_m < 0.0f) ++s.bad_lengths;
  }
  return s;
}

std::string GraphSummary::describe(GraphLevel level) const {
  std::ostringstream os;
  os << "level " << graphLevelName(level) << ": " << nodes << " nodes (" << frontiers
     << " frontiers), " << edges << " edges";
  if (wellFormed()) {
    os << ", well formed";
  } else {
    os << "; faults:";
    if (duplicate_ids) os << " " << duplicate_ids << " duplicate ids";
    if (non_finite_nodes) os << " " << non_finite_nodes << " non-finite nodes";
    if (dangling_edges) os << " " << dangling_edges << " dangling edges";
    if (self_loops) os << " " << self_loops << " self loops";
    if (bad_lengths) os << " " << bad_lengths << " bad edge lengths";
    if (duplicate_edges) os << " " << duplicate_edges << " duplicate edges";
  }
  return os.str();
}

}  // namespace me
