// One planning cycle of the hierarchical graph planner (paper §III-C): G_L → gains and frontiers
// → Dijkstra → G_PW → Dijkstra → DTW clustering → G_C → node and path confidence (eqs. 6–7) →
// follow a confident path or declare a deployment zone. Not thread-safe (keeps caches, the
// sampler and the decision state between cycles).
#pragma once

#include "marsupial_explorer/common/navigation_graph.h"
#include "marsupial_explorer/planning/confidence.h"
#include "marsupial_explorer/planning/deployment_detector.h"
#include "marsupial_explorer/planning/gain_evaluator.h"
#include "marsupial_explorer/planning/global_graph.h"
#include "marsupial_explorer/planning/local_graph.h"
#include "marsupial_explorer/planning/overhead_opening.h"
#include "marsupial_explorer/planning/path_clustering.h"

#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace me {

struct HierarchicalPlannerConfig {
  PlannerMode mode = PlannerMode::kGround;
  LocalGraphConfig local_graph;
  GainEvaluatorConfig gain;
  PathClusteringConfig clustering;
  ConfidenceConfig confidence;
  DeploymentDetectorConfig deployment;
  GlobalGraphConfig global_graph;
  //! ground: the observed-floor rule (floor_along_path.h) every path the robot is sent along obeys
  FloorRuleConfig floor_rule;
  //! ground: a node at a floor's edge (observed floor under it, none beyond_floor_ahead_m ahead
  //! along its heading, or floor lower by more than the step limit) also gets the view of the
  //! aerial robot hovering that far out past it, looking down by beyond_floor_pitch_rad, as its
  //! Φ when that is higher: past a ledge or into a pit the space worth exploring lies below the
  //! floor, in the shadow the edge casts for the ground robot's LiDAR, where a level frustum from
  //! the edge does not look (docs/graph_planner_node.md, "The observed-floor rule")
  double beyond_floor_ahead_m = 1.0;       //!< [m], >= 0
  double beyond_floor_pitch_rad = 0.7854;  //!< [rad], in [0, pi/2]
  //! ground: a node under an opening in the ceiling (overhead_opening.h, a shaft) also gets the
  //! view of the aerial robot at the opening's mouth looking straight up as its Φ when that is
  //! higher; a path that ends at a node whose only frontier is that view ends at a barrier (its
  //! last node T^g 0, as stairs): only the aerial robot can explore up there
  OverheadOpeningConfig overhead;
  double footprint_length_m = 0.99;  //!< l of the bounding box B_G (Husky) [m]
  double footprint_width_m = 0.67;   //!< w of B_G [m]
  double shortcut_radius_m = 3.0;    //!< G_PW: refined edges between path nodes this close [m]
  int max_frontier_paths = 200;      //!< at most this many (highest-gain) frontiers get paths
  //! candidate paths get intermediate nodes so consecutive footprints are at most this far apart
  //! [m] (default: half the footprint length, so the footprints overlap)
  double eval_spacing_m = 0.5;
  //! a cluster whose best-scoring path is penalized (eq. 7) is represented by its best-scoring
  //! member that is not, if one of its first this many members is (0: the best-scoring path
  //! always represents its cluster). The robot can take that route to the same place.
  int max_members_evaluated = 8;
  void validate() const;  //!< also makes the sub-configs' modes agree with `mode`
};

struct PlannerTiming {
  double local_graph_s = 0, gains_s = 0, dijkstra_s = 0, pathways_s = 0, clustering_s = 0,
         confidence_s = 0, total_s = 0;
};

/// What the robot is doing after a cycle (published as the planner's `status`).
enum class PlannerStatus { kExploring, kDeployment, kRepositioning, kComplete };
const char* plannerStatusName(PlannerStatus s);

struct PlanResult {
  IndexedGraph local;                //!< G_L, with gains and frontier flags
  IndexedGraph pathways;             //!< G_PW
  IndexedGraph candidate;            //!< G_C, with T^g, T^s and C(n) on its nodes
  std::vector<EvaluatedPath> paths;  //!< one candidate path per cluster, root first
  DecisionResult decision;
  std::optional<DeploymentZone> deployment;  //!< set when decision == kDeploy
  PlannerStatus status = PlannerStatus::kComplete;
  std::optional<Path3d> repositioning;  //!< kRepositioning: path to the best global frontier
  std::size_t frontier_count = 0;
  PlannerTiming timing;

  /// The candidate paths as message-ready values.
  std::vector<CandidatePath> candidatePaths() const;
};

class HierarchicalPlanner {
 public:
  explicit HierarchicalPlanner(const HierarchicalPlannerConfig& config);

  /// Plans from `robot`. `terrain` is required in ground mode, ignored in aerial mode.
  PlanResult plan(const PlanarPose& robot, const TerrainMap* terrain, const VolumetricMap& volume);

  const HierarchicalPlannerConfig& config() const { return config_; }
  /// Seeds the global graph with a unified graph received from another robot (paper §IV-B); new
  /// node ids start above the graph's. Returns the number of frontiers kept.
  std::size_t seedGlobalGraph(const NavigationGraph& unified);
  /// A place the robot could not pass (StallMonitor): no node, edge or kept global frontier in
  /// it from the next cycle on. At most kMaxKeepOuts are kept, the oldest dropped first.
  void addKeepOut(const KeepOut& zone);
  const std::vector<KeepOut>& keepOuts() const { return local_builder_.keepOuts(); }
  static constexpr std::size_t kMaxKeepOuts = 64;

  const GainEvaluator& gainEvaluator() const { return gains_; }
  const GlobalGraph& globalGraph() const { return global_; }
  /// The unified graph of a cycle that declared a deployment (paper §IV-B); nullopt otherwise.
  std::optional<NavigationGraph> unifiedGraph(const PlanResult& result, const Header& header) const;

 private:
  /// G_L's gains and frontier flags (eq. 5), its shortest-path tree from the root, and the
  /// reachable frontiers, highest Φ first, at most max_frontier_paths (plan's first stage).
  ShortestPathTree localFrontiers(const TerrainMap* terrain, const VolumetricMap& volume,
                                  PlanResult* r, std::vector<std::size_t>* frontiers);
  /// G_PW over the paths to `frontiers`, their DTW clusters, and each cluster's candidate path in
  /// G_C, evaluated (eqs. 6–7).
  void candidatePaths(const std::vector<std::size_t>& frontiers, const TerrainMap* terrain,
                      const VolumetricMap& volume, PlanResult* r);
  /// The detector's decision over r->paths, and the deployment zone of a kDeploy.
  void decide(PlanResult* r);
  IndexedGraph buildPathways(const IndexedGraph& local, const std::vector<std::size_t>& frontiers,
                             const TerrainMap* terrain, const VolumetricMap& volume,
                             std::vector<std::size_t>* pw_frontiers);
  /// Keeps this cycle's local frontiers (with their routes in `local_tree`) and re-evaluates the
  /// kept ones; decides a repositioning when no local path is left.
  void updateGlobalGraph(const PlanarPose& robot, const TerrainMap* terrain,
                         const VolumetricMap& volume, const ShortestPathTree& local_tree,
                         PlanResult* r);
  void evaluatePath(EvaluatedPath* path, const TerrainMap* terrain, const VolumetricMap& volume,
                    IndexedGraph* candidate, const std::vector<std::size_t>& candidate_index);
  /// The G_PW path `path` (root first) as a candidate path in `candidate` (shared G_PW nodes
  /// mapped through *to_c, intermediate nodes every eval_spacing_m), evaluated (eqs. 6–7).
  struct CandidateBuild {
    IndexedGraph* graph;
    std::unordered_map<std::size_t, std::size_t>* to_c;  //!< G_PW index → candidate index
    std::unordered_set<std::uint64_t>* edges;
  };
  EvaluatedPath buildCandidate(const std::vector<std::size_t>& path, const IndexedGraph& pathways,
                               const TerrainMap* terrain, const VolumetricMap& volume,
                               const CandidateBuild& out);

  /// T^g_avg and T^s_avg of one footprint pose. The maps do not change during a cycle, and paths
  /// to different frontiers share nodes and headings, so plan() memoises them per exact pose
  /// (cleared at the start of every cycle: an answer is always the maps' current one).
  struct FootprintTrav {
    double geometric;
    double semantic;
    double geometric_unknown;  //!< fraction of the footprint's terrain cells with no value
  };
  struct PoseKey {
    std::uint64_t x, y, z, yaw;  //!< the doubles' bits
    bool operator==(const PoseKey& o) const {
      return x == o.x && y == o.y && z == o.z && yaw == o.yaw;
    }
  };
  struct PoseKeyHash {
    std::size_t operator()(const PoseKey& k) const;
  };
  /// Φ of the view down past a floor's edge at `node` (see beyond_floor_ahead_m), or -infinity
  /// where the node is at no edge.
  double edgeViewGain(const GraphNode& node, const TerrainMap& terrain,
                      const VolumetricMap& volume);
  /// Φ of the view up into an opening above `node` (overhead_opening.h), or -infinity where
  /// there is none.
  double overheadViewGain(const GraphNode& node, const VolumetricMap& volume);
  /// Φ of a node, local or kept: its view, or for a ground node at a floor's edge the view past
  /// it, or under an opening the view up into it, if larger. One function, so a kept frontier is
  /// re-evaluated as it was found. `overhead_only` (optional): set when the node is a frontier by
  /// the view up alone.
  double nodeGain(const GraphNode& node, const TerrainMap* terrain, const VolumetricMap& volume,
                  bool* overhead_only = nullptr);
  FootprintTrav footprintTrav(const PlanarPose& pose, const TerrainMap& terrain,
                              const VolumetricMap& volume);

  HierarchicalPlannerConfig config_;
  std::unordered_map<PoseKey, FootprintTrav, PoseKeyHash> footprint_memo_;
  //! this cycle's local nodes that are frontiers by the view up into an opening alone (ids)
  std::unordered_set<std::uint64_t> overhead_only_;
  LocalGraphBuilder local_builder_;
  GainEvaluator gains_;
  ConfidenceEvaluator confidence_;
  DeploymentDetector detector_;
  GlobalGraph global_;
  std::uint64_t next_node_id_ = 1;
  std::uint64_t next_zone_id_ = 1;
  std::optional<ZoneId> zone_id_;  //!< kept while the deploy decision holds
};

}  // namespace me
