// Dijkstra (Boost Graph) against Floyd–Warshall on random graphs.
#include "marsupial_explorer/planning/graph_search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace me {
namespace {

std::vector<std::vector<double>> floydWarshall(const WeightedGraph& g) {
  const std::size_t n = g.vertexCount();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> d(n, std::vector<double>(n, inf));
  for (std::size_t i = 0; i < n; ++i) d[i][i] = 0.0;
  for (const auto& e : g.edges()) {
    d[e.a][e.b] = std::min(d[e.a][e.b], e.weight);
    d[e.b][e.a] = std::min(d[e.b][e.a], e.weight);
  }
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) d[i][j] = std::min(d[i][j], d[i][k] + d[k][j]);
  return d;
}

TEST(GraphSearch, DijkstraMatchesFloydWarshallOnRandomGraphs) {
  std::mt19937 rng(13);
  for (int trial = 0; trial < 30; ++trial) {
    const std::size_t n = 5 + trial * 2;
    WeightedGraph g(n);
    std::uniform_int_distribution<std::size_t> v(0, n - 1);
    std::uniform_real_distribution<double> w(0.0, 10.0);
    const std::size_t edges = n * (1 + trial % 4);  // sparse to dense, some disconnected parts
    for (std::size_t e = 0; e < edges; ++e) g.addEdge(v(rng), v(rng), w(rng));
    const auto all = floydWarshall(g);
    const std::size_t root = v(rng);
    const auto tree = shortestPaths(g, root);
    for (std::size_t t = 0; t < n; ++t) {
      if (std::isinf(all[root][t])) {
        EXPECT_FALSE(tree.reachable(t));
        EXPECT_TRUE(tree.pathTo(t).empty());
        continue;
      }
      ASSERT_NEAR(tree.distance[t], all[root][t], 1e-9);
      // The path is connected by edges and its length equals the distance.
      const auto path = tree.pathTo(t);
      ASSERT_FALSE(path.empty());
      EXPECT_EQ(path.front(), root);
      EXPECT_EQ(path.back(), t);
      double length = 0.0;
      for (std::size_t i = 1; i < path.size(); ++i) {
        double best = std::numeric_limits<double>::infinity();
        for (const auto& e : g.edges()) {
          if ((e.a == path[i - 1] && e.b == path[i]) || (e.b == path[i - 1] && e.a == path[i])) {
            best = std::min(best, e.weight);
          }
        }
        ASSERT_TRUE(std::isfinite(best)) << "path uses a missing edge";
        length += best;
      }
      EXPECT_NEAR(length, all[root][t], 1e-9);
    }
  }
}

TEST(GraphSearch, RejectsBadInput) {
  WeightedGraph g(3);
  EXPECT_THROW(g.addEdge(0, 3, 1.0), std::invalid_argument);
  EXPECT_THROW(g.addEdge(0, 1, -1.0), std::invalid_argument);
  EXPECT_THROW(g.addEdge(0, 1, std::nan("")), std::invalid_argument);
  EXPECT_THROW(shortestPaths(g, 5), std::invalid_argument);
  const auto tree = shortestPaths(g, 1);
  EXPECT_EQ(tree.pathTo(1), std::vector<std::size_t>{1});
  EXPECT_FALSE(tree.reachable(0));
}

}  // namespace
}  // namespace me
