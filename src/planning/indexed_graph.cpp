#include "marsupial_explorer/planning/indexed_graph.h"

namespace me {

const char* plannerModeName(PlannerMode mode) {
  return mode == PlannerMode::kGround ? "ground" : "aerial";
}

void IndexedGraph::addEdge(std::size_t a, std::size_t b) {
  graph.addEdge(a, b, (nodes.at(a).position - nodes.at(b).position).norm());
}

NavigationGraph IndexedGraph::toNavigationGraph(GraphLevel level, const Header& header) const {
  NavigationGraph g;
  g.header = header;
  g.level = level;
  g.nodes = nodes;
  g.edges.reserve(graph.edgeCount());
  for (const auto& e : graph.edges()) {
    const double length = (nodes[e.a].position - nodes[e.b].position).norm();
    g.edges.push_back({nodes[e.a].id, nodes[e.b].id, static_cast<float>(length)});
  }
  return g;
}

}  // namespace me
