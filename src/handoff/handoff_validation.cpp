#include "marsupial_explorer/handoff/handoff_validation.h"

#include "marsupial_explorer/common/config_check.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <unordered_map>
#include <utility>

namespace me {

void HandoffLimits::validate() const {
  check(max_nodes, GT, std::size_t{0}, "max_nodes");
  check(max_edges, GT, std::size_t{0}, "max_edges");
  check(max_abs_coordinate_m, GT, 0.0, "max_abs_coordinate_m");
  if (frames.empty()) throw ConfigError("frames", "must name at least one frame");
}

namespace {
ValidationResult refuse(std::string why) { return {false, std::move(why)}; }
bool known(const std::vector<std::string>& frames, const std::string& f) {
  return std::find(frames.begin(), frames.end(), f) != frames.end();
}

// Level, frames and sizes.
ValidationResult checkShape(const HandoffRequest& request, const HandoffLimits& limits) {
  const NavigationGraph& g = request.graph;
  if (g.level != GraphLevel::kUnified) {
    return refuse(std::string("graph level is ") + graphLevelName(g.level) + ", not UNIFIED");
  }
  if (!known(limits.frames, g.header.frame_id)) {
    return refuse("graph frame '" + g.header.frame_id + "' is not a known frame");
  }
  if (!known(limits.frames, request.deployment.header.frame_id)) {
    return refuse("deployment frame '" + request.deployment.header.frame_id +
                  "' is not a known frame");
  }
  if (g.nodes.empty()) return refuse("graph has no nodes");
  if (g.nodes.size() > limits.max_nodes) {
    return refuse("graph has " + std::to_string(g.nodes.size()) + " nodes, more than the limit " +
                  std::to_string(limits.max_nodes));
  }
  if (g.edges.size() > limits.max_edges) {
    return refuse("graph has " + std::to_string(g.edges.size()) + " edges, more than the limit " +
                  std::to_string(limits.max_edges));
  }
  return {true, ""};
}

// Finite, bounded, unique nodes; fills `nodes` (id → node).
ValidationResult checkNodes(const NavigationGraph& g, const HandoffLimits& limits,
                            std::unordered_map<NodeId, const GraphNode*>* nodes) {
  for (const auto& n : g.nodes) {
    if (!n.position.allFinite() || !std::isfinite(n.yaw)) {
      return refuse("node " + std::to_string(n.id.value()) + " has a non-finite pose");
    }
    if (n.position.cwiseAbs().maxCoeff() > limits.max_abs_coordinate_m) {
      return refuse("node " + std::to_string(n.id.value()) + " lies beyond " +
                    std::to_string(limits.max_abs_coordinate_m) + " m");
    }
    if (!nodes->emplace(n.id, &n).second) {
      return refuse("node id " + std::to_string(n.id.value()) + " is not unique");
    }
  }
  return {true, ""};
}

// Edges between existing nodes, no self loops, valid lengths, each undirected pair once.
ValidationResult checkEdges(const NavigationGraph& g,
                            const std::unordered_map<NodeId, const GraphNode*>& nodes) {
  std::set<std::pair<std::uint64_t, std::uint64_t>> pairs;
  for (const auto& e : g.edges) {
    if (!nodes.count(e.from) || !nodes.count(e.to)) {
      return refuse("edge " + std::to_string(e.from.value()) + "-" + std::to_string(e.to.value()) +
                    " names a node that does not exist");
    }
    if (e.from == e.to)
      return refuse("edge at node " + std::to_string(e.from.value()) + " is a self loop");
    if (!std::isfinite(e.length_m) || e.length_m < 0.0f) {
      return refuse("edge " + std::to_string(e.from.value()) + "-" + std::to_string(e.to.value()) +
                    " has an invalid length");
    }
    if (!pairs.insert(undirectedEdgeKey(e.from, e.to)).second) {
      return refuse("edge " + std::to_string(e.from.value()) + "-" + std::to_string(e.to.value()) +
                    " is a duplicate (the graph is undirected: each pair once)");
    }
  }
  return {true, ""};
}

// A finite, unit orientation (a zero or non-finite quaternion is no rotation at all).
ValidationResult checkOrientation(const Quatd& q) {
  const double norm = q.norm();
  if (!std::isfinite(norm)) return refuse("deployment orientation is not finite");
  if (norm < 1e-6) return refuse("deployment orientation is a zero quaternion");
  if (std::abs(norm - 1.0) > 1e-3) {
    return refuse("deployment orientation is not a unit quaternion (norm " + std::to_string(norm) +
                  ")");
  }
  return {true, ""};
}

}  // namespace

ValidationResult validateHandoff(const HandoffRequest& request, const HandoffLimits& limits) {
  const NavigationGraph& g = request.graph;
  std::unordered_map<NodeId, const GraphNode*> nodes;
  // In order, each only after the previous passed (sizes before walking the nodes).
  if (ValidationResult v = checkShape(request, limits); !v.ok) return v;
  if (ValidationResult v = checkNodes(g, limits, &nodes); !v.ok) return v;
  if (ValidationResult v = checkEdges(g, nodes); !v.ok) return v;
  const bool any_frontier =
      std::any_of(g.nodes.begin(), g.nodes.end(), [](const GraphNode& n) { return n.is_frontier; });
  if (!any_frontier) return refuse("graph has no frontier to explore");
  for (NodeId f : request.deployment.frontier_ids) {
    const auto it = nodes.find(f);
    if (it == nodes.end() || !it->second->is_frontier) {
      return refuse("deployment frontier " + std::to_string(f.value()) +
                    " is not a frontier node of the graph");
    }
  }
  if (!request.deployment.position.allFinite()) return refuse("deployment pose is not finite");
  return checkOrientation(request.deployment.orientation);
}

}  // namespace me
