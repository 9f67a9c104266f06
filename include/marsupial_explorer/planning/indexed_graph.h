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
  /// The graph as a message-ready NavigationGraph (edges keep node ids and lengths).
  NavigationGraph toNavigationGraph(GraphLevel level, const Header& header) const;
};

}  // namespace me
