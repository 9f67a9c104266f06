// A planner graph: GraphNode values plus a WeightedGraph over the same dense indices (index 0 is
// the root, the robot's state). Values; not thread-safe to mutate.
#pragma once

#include "marsupial_explorer/common/navigation_graph.h"
#include "marsupial_explorer/planning/graph_search.h"

#include <vector>

namespace me {

enum class PlannerMode { kGround, kAerial };
const char* plannerModeName(PlannerMode mode);

struct IndexedGraph {
  std::vector<GraphNode> nodes;
  WeightedGraph graph;

  std::size_t addNode(const GraphNode& node) {
    nodes.push_back(node);
    return graph.addVertex();
  }
  /// Adds an edge weighted by the Euclidean distance between the two nodes.
  void addEdge(std::size_t a, std::size_t b);
  /// Adds an edge of the given search weight (its length times a cost factor), >= its length.
  void addEdge(std::size_t a, std::size_t b, double weight) { graph.addEdge(a, b, weight); }
  /// The graph as a message-ready NavigationGraph (edges keep node ids and their Euclidean
  /// lengths, not search weights).
  NavigationGraph toNavigationGraph(GraphLevel level, const Header& header) const;
};

}  // namespace me
