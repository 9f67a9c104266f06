#include "marsupial_explorer/planning/graph_search.h"

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace me {

void WeightedGraph::addEdge(std::size_t a, std::size_t b, double weight) {
  if (a >= vertex_count_ || b >= vertex_count_) {
    throw std::invalid_argument("WeightedGraph::addEdge: vertex " + std::to_string(std::max(a, b)) +
                                " does not exist");
  }
  if (!std::isfinite(weight) || weight < 0.0) {
    throw std::invalid_argument("WeightedGraph::addEdge: weight must be finite and >= 0");
  }
  edges_.push_back({a, b, weight});
}

std::vector<std::size_t> ShortestPathTree::pathTo(std::size_t target) const {
  std::vector<std::size_t> path;
  if (!reachable(target)) return path;
  for (std::size_t v = target; v != kNone; v = predecessor[v]) {
    path.push_back(v);
    if (path.size() > distance.size()) return {};  // defensive: a cycle would be a bug
  }
  std::reverse(path.begin(), path.end());
  return path;
}

ShortestPathTree shortestPaths(const WeightedGraph& graph, std::size_t root) {
  using BoostGraph =
      boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property,
                            boost::property<boost::edge_weight_t, double>>;
  if (root >= graph.vertexCount()) {
    throw std::invalid_argument("shortestPaths: root " + std::to_string(root) + " is not a vertex");
  }
  BoostGraph g(graph.vertexCount());
  for (const auto& e : graph.edges()) boost::add_edge(e.a, e.b, e.weight, g);

  ShortestPathTree tree;
  tree.root = root;
  tree.distance.assign(graph.vertexCount(), std::numeric_limits<double>::infinity());
  std::vector<std::size_t> pred(graph.vertexCount());
  boost::dijkstra_shortest_paths(
      g, root,
      boost::predecessor_map(
          boost::make_iterator_property_map(pred.begin(), boost::get(boost::vertex_index, g)))
          .distance_map(boost::make_iterator_property_map(tree.distance.begin(),
                                                          boost::get(boost::vertex_index, g)))
          .distance_inf(std::numeric_limits<double>::infinity()));
  tree.predecessor.assign(graph.vertexCount(), ShortestPathTree::kNone);
  for (std::size_t v = 0; v < pred.size(); ++v) {
    // Boost marks the root and unreachable vertices as their own predecessor.
    if (pred[v] != v && tree.reachable(v)) tree.predecessor[v] = pred[v];
  }
  return tree;
}

}  // namespace me
