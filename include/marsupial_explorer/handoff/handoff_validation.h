// Whole-graph validation of a ground-to-aerial handoff request (paper §IV-B, DESIGN.md §5.5): a bad
// graph is refused with the reason and has no partial effect. Pure, thread-safe.
#pragma once

#include "marsupial_explorer/common/navigation_graph.h"

#include <cstddef>
#include <string>
#include <vector>

namespace me {

struct HandoffLimits {
  std::size_t max_nodes = 5000;  //!< a unified graph is small: more is a bug or an attack
  std::size_t max_edges = 20000;
  double max_abs_coordinate_m = 1e4;          //!< |x|, |y|, |z| of any node [m]
  std::vector<std::string> frames = {"map"};  //!< frames the receiver can transform from
  void validate() const;
};

struct ValidationResult {
  bool ok = false;
  std::string reason;  //!< empty when ok
};

/// Checks, in order: level UNIFIED, a known frame (graph and zone), sizes, finite and bounded
/// coordinates, unique ids, edges between existing nodes (no self loops, valid lengths, each
/// undirected pair once), at least one frontier, that the zone's frontier ids name frontier nodes
/// of the graph, a finite zone position and a unit zone orientation (|‖q‖ − 1| ≤ 1e-3).
ValidationResult validateHandoff(const HandoffRequest& request, const HandoffLimits& limits);

}  // namespace me
