// The global graph (paper §III-C): the robot's trajectory as a chain of nodes, plus frontiers that
// local planning found but did not visit, kept across cycles and dropped once their gain falls
// below Φ_min. Each frontier keeps the local graph's route to it from where the robot stood when
// it was found, so a frontier seen far down a tunnel stays reachable when the robot has driven
// elsewhere. It gives repositioning paths when the local box is exhausted and the "global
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
  double phi_min = 0.35;       //!< frontiers whose re-evaluated gain is <= this are dropped
  double link_radius_m = 4.0;  //!< a frontier without a route links to trajectory nodes this close
  std::size_t max_frontiers = 500;  //!< the lowest-gain frontiers go first beyond this
  void validate() const;
};

class GlobalGraph {
 public:
  explicit GlobalGraph(const GlobalGraphConfig& config);

  /// Appends the robot position when it moved at least trajectory_spacing_m. Ids from *next_id.
  void addRobotPosition(const Vec3d& p, std::uint64_t* next_id);
  /// Adds frontier nodes found this cycle (merging near-duplicates, keeping the higher gain and
  /// its route). routes[i], when given and not empty, is the chain of graph nodes the local graph
  /// reaches frontiers[i] by (from its root, without the frontier): the frontier is linked through
  /// it to the trajectory node nearest its first node. A frontier without a route that is farther
  /// than link_radius_m from every trajectory node is not kept (no known way to it), nor is a
  /// route whose first node is that far.
  void addFrontiers(const std::vector<GraphNode>& frontiers,
                    const std::vector<std::vector<GraphNode>>& routes = {});
  /// Seeds the graph from another robot's unified graph (paper §IV-B): its non-frontier nodes
  /// join the trajectory (places known to be reachable), its frontiers are added as above.
  /// Returns the number of frontiers kept.
  std::size_t seed(const NavigationGraph& unified);
  /// Re-evaluates every kept frontier's gain and drops those at or below phi_min.
  /// Returns the number dropped.
  std::size_t revalidate(const std::function<double(const GraphNode&)>& gain);

  /// The kept frontiers, in the order kept.
  std::vector<GraphNode> frontiers() const;
  const std::vector<GraphNode>& trajectory() const { return trajectory_; }

  /// Trajectory chain + frontiers, each frontier linked through its route (nodes shared by two
  /// routes, by id, appear once) or, without one, to its nearest trajectory node.
  IndexedGraph graph() const;
  /// A straight way from the robot to a trajectory node (the map's collision rule), or null.
  using JoinRule = std::function<bool(const Vec3d& from, const Vec3d& to)>;
  /// Shortest path along the graph from the trajectory node nearest to `from` to the frontier
  /// with the best gain − w_length·distance (+ the commitment's bonus for a frontier near the goal
  /// followed last cycle); nullopt when there are no frontiers. `from` joins the trajectory nodes
  /// about as near as the nearest; with `joinable`, only those it admits (the trajectory's own
  /// chain was flown or driven, the robot's straight way to it was not: from a loft beside a
  /// shaft's mouth the nearest node is down the shaft, past its rim), unless it admits none.
  std::optional<Path3d> repositioningPath(const Vec3d& from, double w_length,
                                          std::vector<NodeId>* node_ids = nullptr,
                                          const GoalCommitment& commitment = {},
                                          const JoinRule& joinable = nullptr) const;

 private:
  struct Kept {
    GraphNode node;
    std::vector<GraphNode> route;  //!< from the local graph's root to the frontier (exclusive)
  };
  std::optional<std::size_t> nearestTrajectoryNode(const Vec3d& p) const;
  /// graph(), with the index of each kept frontier in it.
  IndexedGraph graph(std::vector<std::size_t>* frontier_index) const;

  GlobalGraphConfig config_;
  std::vector<GraphNode> trajectory_;
  std::vector<Kept> frontiers_;
};

}  // namespace me
