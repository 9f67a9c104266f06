// The HandoffLog record both ends of the handoff publish on `handoff_log` (paper §IV-B): counts
// and sizes taken from the HandoffGraph request itself, so both sides measure the same payload.
// Header-only (used by graph_handoff_node and the ground side's HandoffClient); stateless.
#pragma once

#include <marsupial_explorer/HandoffGraph.h>
#include <marsupial_explorer/HandoffLog.h>
#include <ros/ros.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace me {

/// A record of `req` with the given outcome (HandoffLog::ACCEPTED …) and reason; `map_bytes` is
/// the ground robot's full TSDF map then (0 = unknown), `attempts` the ground side's call count.
inline ::marsupial_explorer::HandoffLog makeHandoffLog(
    const ::marsupial_explorer::HandoffGraph::Request& req, std::uint8_t outcome,
    const std::string& reason, const std::string& side, std::uint32_t frontiers_accepted,
    std::uint32_t attempts, std::uint64_t map_bytes) {
  ::marsupial_explorer::HandoffLog log;
  log.header.stamp = ros::Time::now();
  log.header.frame_id = req.graph.header.frame_id;
  log.side = side;
  log.id = req.id;
  log.outcome = outcome;
  log.reason = reason;
  log.node_count = static_cast<std::uint32_t>(req.graph.nodes.size());
  log.edge_count = static_cast<std::uint32_t>(req.graph.edges.size());
  log.frontier_count = static_cast<std::uint32_t>(
      std::count_if(req.graph.nodes.begin(), req.graph.nodes.end(),
                    [](const ::marsupial_explorer::GraphNode& n) { return n.is_frontier; }));
  log.frontiers_accepted = frontiers_accepted;
  log.attempts = attempts;
  log.payload_bytes = ros::serialization::serializationLength(req);
  log.map_bytes = map_bytes;
  log.payload_to_map_ratio =
      map_bytes > 0 ? static_cast<double>(log.payload_bytes) / static_cast<double>(map_bytes)
                    : std::numeric_limits<double>::quiet_NaN();
  return log;
}

/// "accepted", "refused", "repeated", "gave up" (for log lines).
inline const char* handoffOutcomeName(std::uint8_t outcome) {
  switch (outcome) {
    case ::marsupial_explorer::HandoffLog::ACCEPTED:
      return "accepted";
    case ::marsupial_explorer::HandoffLog::REFUSED:
      return "refused";
    case ::marsupial_explorer::HandoffLog::REPEATED:
      return "repeated";
    case ::marsupial_explorer::HandoffLog::GAVE_UP:
      return "gave up";
  }
  return "?";
}

}  // namespace me
