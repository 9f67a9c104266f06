// The global graph (paper §III-C): the robot's trajectory as a chain of nodes, plus frontiers that
// local planning found but did not visit, kept across cycles and dropped once their gain falls
// below Φ_min. It gives repositioning paths when the local box is exhausted and the "global
// frontiers" part of the unified graph. Not thread-safe.
#pragma once

#include "marsupial_explorer/common/navigation_graph.h"
#include "marsupial_explorer/planning/dtw.h"
#include "marsupial_explorer/planning/goal_commitment.h"
#include "marsupial_explorer/planning/indexed_graph.h"

#include <functional>
#include <optional>
#include <vector>

namespace me {

struct GlobalGraphConfig {
  double trajectory_spacing_m = 1.0;     //!< a new trajectory node every this far [m]
  double frontier_merge_radius_m = 1.5;  //!< a frontier this close to a kept one is the same [m]
  double phi_min = 0.35;            //!< frontiers whose re-evaluated gain is <= this are dropped
  double link_radius_m = 4.0;       //!< a frontier links to trajectory nodes this close [m]
  std::size_t max_frontiers = 500;  //!< the lowest-gain frontiers go first beyond this
  void validate() const;
};

class GlobalGraph {
 public:
  explicit GlobalGraph(const GlobalGraphConfig& config);

  /// Appends the robot position when it moved at least trajectory_spacing_m. Ids from *next_id.
  void addRobotPosition(const Vec3d& p, std::uint64_t* next_id);
  /// Adds frontier nodes found this cycle (merging near-duplicates, keeping the higher gain).
  /// Frontiers farther than link_radius_m from every trajectory node are not kept (unreachable).
  void addFrontiers(const std::vector<GraphNode>& frontiers);
  /// Seeds the graph from another robot's unified graph (paper §IV-B): its non-frontier nodes
  /// join the trajectory (places known to be reachable), its frontiers are added as above.
  /// Returns the number of frontiers kept.
  std::size_t seed(const NavigationGraph& unified);
  /// Re-evaluates every kept frontier's gain and drops those at or below phi_min.
  /// Returns the number dropped.
  std::size_t revalidate(const std::function<double(const GraphNode&)>& gain);

  const std::vector<GraphNode>& frontiers() const { return frontiers_; }
  const std::vector<GraphNode>& trajectory() const { return trajectory_; }

  /// Trajectory chain + frontiers, each frontier linked to its nearest trajectory node.
  IndexedGraph graph() const;
  /// Shortest path along the graph from the trajectory node nearest to `from` to the frontier
  /// with the best gain − w_length·distance (+ the commitment's bonus for a frontier near the goal
  /// followed last cycle); nullopt when there are no frontiers.
  std::optional<Path3d> repositioningPath(const Vec3d& from, double w_length,
                                          std::vector<NodeId>* node_ids = nullptr,
                                          const GoalCommitment& commitment = {}) const;

 private:
  std::optional<std::size_t> nearestTrajectoryNode(const Vec3d& p) const;

  GlobalGraphConfig config_;
  std::vector<GraphNode> trajectory_;
  std::vector<GraphNode> frontiers_;
};

}  // namespace me
