#include "marsupial_explorer/planning/deployment_detector.h"

#include "marsupial_explorer/common/config_check.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace me {

void DeploymentDetectorConfig::validate() const {
  checkInRange(go_threshold, 0.0, 1.0, "go_threshold");
  check(phi_deploy, GT, -1e9, "phi_deploy");
  check(w_confidence, GE, 0.0, "w_confidence");
  check(w_gain, GE, 0.0, "w_gain");
  check(w_length, GE, 0.0, "w_length");
  check(hysteresis_cycles, GE, 1, "hysteresis_cycles");
  check(w_commit, GE, 0.0, "w_commit");
  check(commit_radius_m, GT, 0.0, "commit_radius_m");
  approach.validate();
  zone.validate();
}

const char* decisionName(Decision d) {
  switch (d) {
    case Decision::kExplore:
      return "explore";
    case Decision::kDeploy:
      return "deploy";
    case Decision::kNoPath:
      return "no_path";
  }
  return "unknown";
}

DeploymentDetector::DeploymentDetector(const DeploymentDetectorConfig& config) : config_(config) {
  config_.validate();
  commitment_.bonus = config_.w_commit;
  commitment_.radius_m = config_.commit_radius_m;
}

void DeploymentDetector::reset() {
  current_ = pending_ = Decision::kNoPath;
  pending_cycles_ = 0;
  commitment_.goal.reset();
  held_path_.reset();
}

namespace {
double maxFrontierGain(const EvaluatedPath& p, std::size_t from) {
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t i = from; i < p.node_gain.size() && i < p.is_frontier.size(); ++i) {
    if (p.is_frontier[i]) best = std::max(best, p.node_gain[i]);
  }
  return best;
}
}  // namespace

double DeploymentDetector::exploreUtility(const EvaluatedPath& p, double confidence,
                                          double gain) const {
  return config_.w_confidence * confidence + config_.w_gain * (std::isfinite(gain) ? gain : 0.0) -
         config_.w_length * p.length_m +
         (p.positions.empty() ? 0.0 : commitment_.bonusFor(p.positions.back()));
}

bool DeploymentDetector::confidentCandidate(const EvaluatedPath& p, std::size_t i,
                                            DecisionResult* out) const {
  if (p.confidence.penalized || p.confidence.confidence < config_.go_threshold) return false;
  // The observed-floor rule: driven only as far as its floor is observed. A path whose drivable
  // part ends nearer than approach_min_m cannot be followed: the robot is as near as it gets to
  // the unobserved floor, and the floor's end is a barrier (tryDeploy).
  const std::size_t end = std::min(p.node_ids.size(), drivableNodes(p.positions, p.drivable_m));
  if (noNearerLook(p, end, config_.approach)) return false;
  *out = DecisionResult{};
  out->decision = Decision::kExplore;
  out->path_index = i;
  out->follow_end = end;
  out->utility = exploreUtility(p, p.confidence.confidence, maxFrontierGain(p, 0));
  std::ostringstream os;
  os << "confident path " << i << ": Pi_C " << p.confidence.confidence
     << " >= " << config_.go_threshold;
  if (end < p.node_ids.size()) {
    os << ", driven " << lengthTo(p, end - 1) << " m to its floor's end ("
       << floorEndKindName(p.floor_end.kind) << " at " << p.floor_end.at_m << " m)";
  }
  out->reason = os.str();
  return true;
}

bool DeploymentDetector::approachCandidate(const EvaluatedPath& p, std::size_t i,
                                           DecisionResult* out) const {
  const std::optional<std::size_t> approach_end = approachEnd(p, config_.approach, config_.zone);
  if (!approach_end) return false;
  const std::size_t end = *approach_end;
  const double gain = maxFrontierGain(p, p.confidence.first_critical);
  if (!(gain >= config_.phi_deploy)) return false;
  *out = DecisionResult{};
  out->decision = Decision::kExplore;
  out->approach = true;
  out->path_index = i;
  out->follow_end = end + 1;
  // Ranked as a confident path would be, on the evidence so far: the mean C of all its nodes
  // (Π_C without the penalty, since the barrier is not observed) and the frontier gain beyond it.
  out->utility = exploreUtility(p, p.confidence.mean, gain);
  std::ostringstream os;
  os << "approaching path " << i << " to observe node " << p.node_ids[p.confidence.first_critical]
     << " (C " << p.node_confidence[p.confidence.first_critical]
     << ", terrain unknown), frontier gain beyond " << gain;
  out->reason = os.str();
  return true;
}

bool DeploymentDetector::tryExplore(const std::vector<EvaluatedPath>& paths,
                                    DecisionResult* out) const {
  // The confident paths and the approach the robot is on (its path still ends at the goal it
  // followed last cycle) compete on utility; another approach is taken only when neither exists.
  // So the robot does not turn towards an unobserved barrier while it can drive on, and it does
  // not leave an approach for the first confident path elsewhere (a side branch behind the robot
  // while it drives to look at a barrier ahead; docs/planner_tuning.md has the run).
  bool found = false;
  bool found_approach = false;
  DecisionResult candidate;
  DecisionResult approach;
  const auto keepBest = [](const DecisionResult& c, DecisionResult* best, bool* have) {
    if (!*have || c.utility > best->utility) {
      *best = c;
      *have = true;
    }
  };
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const auto& p = paths[i];
    if (confidentCandidate(p, i, &candidate)) {
      keepBest(candidate, out, &found);
    } else if (approachCandidate(p, i, &candidate)) {
      if (!p.positions.empty() && commitment_.holds(p.positions.back())) {
        keepBest(candidate, out, &found);
      } else {
        keepBest(candidate, &approach, &found_approach);
      }
    }
  }
  if (!found && found_approach) {
    *out = approach;
    found = true;
  }
  return found;
}

bool DeploymentDetector::tryDeploy(const std::vector<EvaluatedPath>& paths,
                                   DecisionResult* out) const {
  bool found = false;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const auto& p = paths[i];
    // The barrier: the first critical node, or where the floor ends on a path that is confident
    // but cannot be driven nearer to its unobserved floor (a ledge whose lower floor is out of
    // the elevation map's band, a pit too deep to see into).
    const std::size_t critical = barrierIndex(p);
    if (critical >= p.node_ids.size()) continue;
    // The zone: the last confident node before the barrier that stands on mapped terrain within
    // the path's drivable length, so the robot can drive to it. Unknown terrain reads as
    // confident (C >= 0.984 with the shipped unknown values): without this, the zone of a barrier
    // beyond an unobserved pit floor lay over the pit, and the Husky drove to its edge.
    const std::size_t zone = lastMappedBeforeBarrier(p, critical, config_.zone);
    // A barrier is terrain the robot has observed: a critical node whose T^g is unknown (beyond
    // the elevation grid) has its C from the unknown value and from the few voxels seen there,
    // e.g. a wall's column seen at a distance across a wide junction (a false zone). The robot
    // approaches it to look (approachCandidate, or a confident path's drivable part), unless it
    // is as near as it can get.
    if (mustApproach(p, critical, config_.zone, config_.approach)) continue;
    const double gain = maxFrontierGain(p, critical);
    if (!(gain >= config_.phi_deploy)) continue;
    // Ranked as the explore utility ranks paths: the nearer of two barriers worth it wins (the
    // stairs ahead of the robot, not a shaft it passed under on its way there).
    const double utility = gain - config_.w_length * lengthTo(p, zone);
    if (found && utility <= out->utility) continue;
    DecisionResult r;
    r.decision = Decision::kDeploy;
    r.path_index = i;
    r.barrier_index = zone;
    r.follow_end = zone + 1;
    for (std::size_t k = critical; k < p.node_ids.size() && k < p.is_frontier.size(); ++k) {
      if (p.is_frontier[k]) r.frontiers_beyond.push_back(p.node_ids[k]);
    }
    r.utility = utility;
    std::ostringstream os;
    os << "path " << i;
    if (p.confidence.penalized && critical == p.confidence.first_critical) {
      os << " penalized at node " << p.node_ids[critical] << " (C " << p.node_confidence[critical]
         << (barrierObserved(p, critical) ? "" : ", terrain unknown");
      if (critical == p.floor_barrier && p.floor_end.observed()) {
        os << ", the floor ends: " << floorEndKindName(p.floor_end.kind);
      }
      if (critical == p.overhead_barrier) os << ", an opening overhead";
      os << ")";
    } else {
      os << ": its floor ends at node " << p.node_ids[critical] << " ("
         << floorEndKindName(p.floor_end.kind) << ", no nearer look)";
    }
    os << ", frontier gain beyond " << gain << " >= phi_deploy " << config_.phi_deploy;
    r.reason = os.str();
    *out = r;
    found = true;
  }
  return found;
}

bool DeploymentDetector::tryDecision(Decision d, const std::vector<EvaluatedPath>& paths,
                                     DecisionResult* out) const {
  switch (d) {
    case Decision::kExplore:
      return tryExplore(paths, out);
    case Decision::kDeploy:
      return tryDeploy(paths, out);
    case Decision::kNoPath:
      *out = DecisionResult{};
      out->reason = paths.empty() ? "no candidate paths"
                                  : "no confident path and no frontier worth a deployment";
      return true;
  }
  return false;
}

DecisionResult DeploymentDetector::decideOnce(const std::vector<EvaluatedPath>& paths) const {
  DecisionResult r;
  if (tryDecision(Decision::kExplore, paths, &r)) return r;
  if (tryDecision(Decision::kDeploy, paths, &r)) return r;
  tryDecision(Decision::kNoPath, paths, &r);
  return r;
}

DecisionResult DeploymentDetector::update(const std::vector<EvaluatedPath>& paths) {
  DecisionResult r = updateDecision(paths);
  if (r.decision == Decision::kDeploy && !r.held && r.path_index < paths.size()) {
    held_path_ = paths[r.path_index];
    held_decision_ = r;
  } else if (r.decision != Decision::kDeploy) {
    held_path_.reset();
  }
  if (r.decision == Decision::kExplore && r.path_index < paths.size() &&
      !paths[r.path_index].positions.empty()) {
    commitment_.goal = paths[r.path_index].positions.back();
  }
  return r;
}

std::string DeploymentDetector::pendingText() const {
  return "'" + std::string(decisionName(pending_)) + "' seen " + std::to_string(pending_cycles_) +
         "/" + std::to_string(config_.hysteresis_cycles) + " cycles";
}

DecisionResult DeploymentDetector::updateDecision(const std::vector<EvaluatedPath>& paths) {
  // A deployment in force is not refuted by a cycle without a single candidate path: near the
  // barrier the frontiers past it come and go with G_L's samples (held-out world 2001: a zone at
  // the foot of stairs declared, dropped in the next cycle for "no candidate paths", the robot
  // sent to reposition, 13 times in 190 s). The robot drives on to the zone along its path.
  if (paths.empty() && current_ == Decision::kDeploy && held_path_) {
    DecisionResult held = held_decision_;
    held.held = true;
    held.reason = "deployment held (no candidate paths this cycle): " + held_decision_.reason;
    return held;
  }
  const DecisionResult raw = decideOnce(paths);
  // A cycle without a single candidate path neither confirms nor refutes a deployment waiting for
  // its cycles: at a pit's rim the paths over it come and go with G_L's samples, and a robot
  // standing there waited for good. It keeps its count; the robot stops (or repositions).
  if (paths.empty() && pending_ == Decision::kDeploy && pending_cycles_ > 0 &&
      current_ != Decision::kDeploy) {
    current_ = Decision::kNoPath;
    DecisionResult held = raw;
    held.reason = "waiting for a deployment to be confirmed (no candidate paths this cycle; " +
                  pendingText() + ")";
    return held;
  }
  // Leaving "no path" for exploring needs no confirmation: there is nothing to hold. A deployment
  // always does: it hands the mission to the aerial robot and cannot be taken back.
  if (raw.decision == current_ ||
      (current_ == Decision::kNoPath && raw.decision != Decision::kDeploy)) {
    current_ = raw.decision;
    pending_ = raw.decision;
    pending_cycles_ = 0;
    return raw;
  }
  if (raw.decision == pending_) {
    ++pending_cycles_;
  } else {
    pending_ = raw.decision;
    pending_cycles_ = 1;
  }
  if (pending_cycles_ >= config_.hysteresis_cycles) {
    current_ = raw.decision;
    pending_cycles_ = 0;
    return raw;
  }
  const std::string seen = pendingText();
  // Not confirmed yet: keep the current decision if this cycle's paths still support it.
  DecisionResult held;
  if (tryDecision(current_, paths, &held)) {
    held.reason += " (held; " + seen + ")";
    return held;
  }
  if (raw.decision == Decision::kDeploy) {  // wait, stopped, until the deployment is confirmed
    current_ = Decision::kNoPath;
    tryDecision(Decision::kNoPath, paths, &held);
    held.reason = "waiting for a deployment to be confirmed (" + seen + ")";
    return held;
  }
  current_ = raw.decision;  // the current decision is impossible now: switch at once
  pending_cycles_ = 0;
  return raw;
}

}  // namespace me
