// Core twins of the graph messages (GraphNode, GraphEdge, NavigationGraph, CandidatePath,
// DeploymentZone, HandoffGraph.srv) and a structural summary of a graph. Values, thread-safe.
#pragma once

#include "marsupial_explorer/common/types.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace me {

/// The levels of the graph hierarchy (paper §III-C, §IV-B); values match NavigationGraph.msg.
enum class GraphLevel : std::uint8_t {
  kLocal = 0,      //!< G_L
  kPathways = 1,   //!< G_PW
  kCandidate = 2,  //!< G_C
  kUnified = 3,    //!< shared with the aerial robot
  kGlobal = 4,     //!< unexplored frontiers kept for later
};
constexpr std::uint8_t kMaxGraphLevel = 4;
const char* graphLevelName(GraphLevel level);

struct GraphNode {
  NodeId id;
  Vec3d position = Vec3d::Zero();    //!< [m], in the graph's frame
  double yaw = 0.0;                  //!< [rad]
  float volumetric_gain = 0.0f;      //!< Φ(n), paper eq. 5
  float trav_geometric = kUnknownF;  //!< T^g_avg, NaN = unknown
  float trav_semantic = kUnknownF;   //!< T^s_avg, NaN = unknown
  float confidence = kUnknownF;      //!< C(n), paper eq. 6
  bool is_frontier = false;
};

struct GraphEdge {
  NodeId from;
  NodeId to;
  float length_m = 0.0f;
};

struct NavigationGraph {
  Header header;
  GraphLevel level = GraphLevel::kLocal;
  std::vector<GraphNode> nodes;
  std::vector<GraphEdge> edges;
};

/// A path through G_C and its confidence Π_C (paper eq. 7).
struct CandidatePath {
  std::vector<NodeId> node_ids;
  float confidence = 0.0f;
  bool penalized = false;  //!< some node had C(n) <= C_crit
};

struct DeploymentZone {
  Header header;
  ZoneId id;
  Vec3d position = Vec3d::Zero();
  Quatd orientation = Quatd::Identity();
  float path_confidence = 0.0f;
  std::vector<NodeId> frontier_ids;
  std::string reason;
};

/// HandoffGraph.srv, request and response.
struct HandoffRequest {
  HandoffId id;
  NavigationGraph graph;
  DeploymentZone deployment;
};
struct HandoffResponse {
  bool accepted = false;
  std::string message;
  std::uint32_t frontiers_accepted = 0;
};

/// What a graph contains and what is wrong with it.
struct GraphSummary {
  std::size_t nodes = 0;
  std::size_t edges = 0;
  std::size_t frontiers = 0;
  std::size_t duplicate_ids = 0;     //!< nodes whose id an earlier node already has
  std::size_t non_finite_nodes = 0;  //!< position or yaw not finite
  std::size_t dangling_edges = 0;    //!< an end id names no node
  std::size_t self_loops = 0;
  std::size_t bad_lengths = 0;      //!< negative or non-finite length
  std::size_t duplicate_edges = 0;  //!< edges whose undirected pair an earlier edge already has
  bool wellFormed() const {
    return duplicate_ids == 0 && non_finite_nodes == 0 && dangling_edges == 0 && self_loops == 0 &&
           bad_lengths == 0 && duplicate_edges == 0;
  }
  /// One line, e.g. "level UNIFIED: 12 nodes (3 frontiers), 11 edges, well formed".
  std::string describe(GraphLevel level) const;
};

/// The key of an undirected edge: the same for a-b and b-a.
inline std::pair<std::uint64_t, std::uint64_t> undirectedEdgeKey(NodeId a, NodeId b) {
  const std::uint64_t x = a.value(), y = b.value();
  return x < y ? std::make_pair(x, y) : std::make_pair(y, x);
}

/// Counts nodes, edges and structural faults in O(nodes + edges · log edges).
GraphSummary summarizeGraph(const NavigationGraph& graph);

}  // namespace me
