// Shortest paths on an undirected weighted graph with the Boost Graph Library's Dijkstra
// (paper §III-C: root → every frontier, on G_L and again on G_PW). Not thread-safe to mutate;
// const queries may run concurrently.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

namespace me {

/// Vertices are dense indices 0..n-1; edges are undirected with non-negative weights.
class WeightedGraph {
 public:
  explicit WeightedGraph(std::size_t vertex_count = 0) : vertex_count_(vertex_count) {}
  std::size_t vertexCount() const { return vertex_count_; }
  std::size_t edgeCount() const { return edges_.size(); }
  /// Adds vertex count by one and returns the new index.
  std::size_t addVertex() { return vertex_count_++; }
  /// Throws std::invalid_argument for an unknown vertex or a negative / non-finite weight.
  void addEdge(std::size_t a, std::size_t b, double weight);

  struct Edge {
    std::size_t a, b;
    double weight;
  };
  const std::vector<Edge>& edges() const { return edges_; }

 private:
  std::size_t vertex_count_;
  std::vector<Edge> edges_;
};

/// Distances and predecessors from one root; unreachable vertices have infinite distance.
struct ShortestPathTree {
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::size_t root = kNone;
  std::vector<double> distance;
  std::vector<std::size_t> predecessor;  //!< kNone for the root and unreachable vertices

  bool reachable(std::size_t v) const {
    return v < distance.size() && distance[v] < std::numeric_limits<double>::infinity();
  }
  /// Vertices from the root to `target` inclusive; empty when unreachable.
  std::vector<std::size_t> pathTo(std::size_t target) const;
};

/// Dijkstra from `root` (boost::dijkstra_shortest_paths). O((V + E) log V).
ShortestPathTree shortestPaths(const WeightedGraph& graph, std::size_t root);

}  // namespace me
