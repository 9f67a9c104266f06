// Decides each planning cycle whether the ground robot drives on along a confident candidate
// path or declares an aerial deployment zone at the barrier of a penalized but valuable path
// (paper §III-C, §IV-A), with hysteresis so one noisy cycle does not flip the decision. The
// decision weighs the paths' utilities against go_threshold and phi_deploy; where a zone stands
// is zone_placement.h's, and when the robot drives nearer to an unobserved barrier instead is
// approach_policy.h's. What the robot is then sent along: followed_path.h.
// Not thread-safe (keeps the decision state between cycles).
#pragma once

#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/planning/approach_policy.h"
#include "marsupial_explorer/planning/evaluated_path.h"
#include "marsupial_explorer/planning/goal_commitment.h"
#include "marsupial_explorer/planning/zone_placement.h"

#include <optional>
#include <string>
#include <vector>

namespace me {

struct DeploymentDetectorConfig {
  double go_threshold = 0.9;  //!< a path with Π_C >= this (and not penalized) may be followed
  double phi_deploy = 0.55;   //!< frontier gain beyond a barrier that makes deployment worth it
  //! utility of a confident path = w_confidence·Π_C + w_gain·max frontier Φ − w_length·length_m
  double w_confidence = 4.0;
  double w_gain = 0.5;
  double w_length = 0.02;     //!< [1/m]
  int hysteresis_cycles = 3;  //!< consecutive cycles a changed decision needs before it holds
  //! goal commitment: utility added to a confident path ending within commit_radius_m of the
  //! goal followed last cycle (0.2 = 10 m of path length at w_length 0.02, or 0.4 of Φ)
  double w_commit = 0.2;
  double commit_radius_m = 1.0;  //!< [m], > 0
  //! when the robot drives nearer to an unobserved barrier instead of deploying
  //! (`deployment/approach_unobserved`, `deployment/approach_min_m`)
  ApproachPolicyConfig approach;
  //! where the zone (and an approach's end) stands before the barrier
  //! (`deployment/zone_setback_m`, `deployment/zone_max_unknown`)
  ZonePlacementConfig zone;
  void validate() const;  //!< also the zone and approach configs; throws ConfigError
};

enum class Decision { kExplore, kDeploy, kNoPath };
const char* decisionName(Decision d);

struct DecisionResult {
  Decision decision = Decision::kNoPath;
  std::size_t path_index = 0;     //!< the path to follow (kExplore) or to deploy along (kDeploy)
  std::size_t barrier_index = 0;  //!< kDeploy: index of the deployment-zone node in that path
  //! the path's nodes [0, follow_end) are to be driven: the whole path, or up to the zone (kDeploy)
  //! or to the last mapped node before an unobserved barrier (an approach)
  //! (never past the path's drivable length, EvaluatedPath::drivable_m)
  std::size_t follow_end = 0;
  bool approach = false;  //!< kExplore along a penalized path towards its unobserved barrier
  std::vector<NodeId> frontiers_beyond;  //!< kDeploy: frontier nodes past the barrier
  //! kDeploy: the deployment in force, held through a cycle without candidate paths; path_index
  //! refers to DeploymentDetector::heldPath(), not to this cycle's paths
  bool held = false;
  //! kExplore: the path's utility; kDeploy: the frontier gain beyond the barrier less
  //! w_length × the path length to the zone (the nearer of two barriers worth it wins)
  double utility = 0.0;
  std::string reason;
};

class DeploymentDetector {
 public:
  explicit DeploymentDetector(const DeploymentDetectorConfig& config);

  /// The decision this cycle's paths support, without hysteresis.
  DecisionResult decideOnce(const std::vector<EvaluatedPath>& paths) const;
  /// The decision in force after this cycle (hysteresis applied).
  DecisionResult update(const std::vector<EvaluatedPath>& paths);
  Decision current() const { return current_; }
  /// The goal followed after the last update (the chosen explore path's end), with the bonus.
  const GoalCommitment& commitment() const { return commitment_; }
  /// The path of the deployment in force (the last one decided), or nullptr.
  const EvaluatedPath* heldPath() const { return held_path_ ? &*held_path_ : nullptr; }
  /// Another goal to stay with (e.g. a repositioning target), or none.
  void commitTo(const std::optional<Vec3d>& goal) { commitment_.goal = goal; }
  void reset();

 private:
  DecisionResult updateDecision(const std::vector<EvaluatedPath>& paths);
  /// "'<pending decision>' seen k/hysteresis_cycles cycles"
  std::string pendingText() const;
  /// utility of driving along p: w_confidence·confidence + w_gain·gain − w_length·length_m, plus
  /// the goal commitment's bonus for its end
  double exploreUtility(const EvaluatedPath& p, double confidence, double gain) const;
  /// p (the i-th path) as a confident path to follow whole, or as an approach to its unobserved
  /// barrier (approachEnd) worth the frontier gain beyond it; false if it is neither
  bool confidentCandidate(const EvaluatedPath& p, std::size_t i, DecisionResult* out) const;
  bool approachCandidate(const EvaluatedPath& p, std::size_t i, DecisionResult* out) const;
  /// the best of the confident paths and the approach being followed; else the best approach
  bool tryExplore(const std::vector<EvaluatedPath>& paths, DecisionResult* out) const;
  bool tryDeploy(const std::vector<EvaluatedPath>& paths, DecisionResult* out) const;
  bool tryDecision(Decision d, const std::vector<EvaluatedPath>& paths, DecisionResult* out) const;

  DeploymentDetectorConfig config_;
  Decision current_ = Decision::kNoPath;
  Decision pending_ = Decision::kNoPath;
  int pending_cycles_ = 0;
  GoalCommitment commitment_;
  std::optional<EvaluatedPath> held_path_;  //!< the deployment in force: its path and decision
  DecisionResult held_decision_;
};

}  // namespace me
