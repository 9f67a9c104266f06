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
  check(approach_min_m, GE, 0.0, "approach_min_m");
  check(zone_setback_m, GE, 0.0, "zone_setback_m");
  checkInRange(zone_max_unknown, 0.0, 1.0, "zone_max_unknown");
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
}

namespace {
double maxFrontierGain(const EvaluatedPath& p, std::size_t from) {
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t i = from; i < p.node_gain.size() && i < p.is_frontier.size(); ++i) {
    if (p.is_frontier[i]) best = std::max(best, p.node_gain[i]);
  }
  return best;
}

double lengthTo(const EvaluatedPath& p, std::size_t index) {
  double len = 0.0;
  for (std::size_t k = 0; k < index && k + 1 < p.positions.size(); ++k) {
    len += (p.positions[k + 1] - p.positions[k]).norm();
  }
  return len;
}

bool mappedEnough(const EvaluatedPath& p, std::size_t k, double max_unknown) {
  return (k >= p.terrain_known.size() || p.terrain_known[k]) &&
         (k >= p.terrain_unknown_fraction.size() || p.terrain_unknown_fraction[k] <= max_unknown);
}

/// The last node before p's first critical one whose terrain is mapped (at most `max_unknown` of
/// its footprint unmapped) and that is at least `setback_m` of path before it (else the root).
std::size_t lastMappedBeforeBarrier(const EvaluatedPath& p, double setback_m, double max_unknown) {
  const std::size_t critical = p.confidence.first_critical;
  const double critical_at = lengthTo(p, critical);
  std::size_t zone = critical == 0 ? 0 : critical - 1;
  while (zone > 0 &&
         (!mappedEnough(p, zone, max_unknown) || critical_at - lengthTo(p, zone) < setback_m)) {
    --zone;
  }
  return zone;
}

bool barrierObserved(const EvaluatedPath& p) {
  const std::size_t critical = p.confidence.first_critical;
  return critical >= p.terrain_known.size() || p.terrain_known[critical];
}
}  // namespace

bool DeploymentDetector::tryExplore(const std::vector<EvaluatedPath>& paths,
                                    DecisionResult* out) const {
  bool found = false;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const auto& p = paths[i];
    if (p.confidence.penalized || p.confidence.confidence < config_.go_threshold) continue;
    const double gain = maxFrontierGain(p, 0);
    const double u = config_.w_confidence * p.confidence.confidence +
                     config_.w_gain * (std::isfinite(gain) ? gain : 0.0) -
                     config_.w_length * p.length_m +
                     (p.positions.empty() ? 0.0 : commitment_.bonusFor(p.positions.back()));
    if (!found || u > out->utility) {
      *out = DecisionResult{};
      out->decision = Decision::kExplore;
      out->path_index = i;
      out->follow_end = p.node_ids.size();
      out->utility = u;
      std::ostringstream os;
      os << "confident path " << i << ": Pi_C " << p.confidence.confidence
         << " >= " << config_.go_threshold;
      out->reason = os.str();
      found = true;
    }
  }
  return found || tryApproach(paths, out);
}

bool DeploymentDetector::tryApproach(const std::vector<EvaluatedPath>& paths,
                                     DecisionResult* out) const {
  if (!config_.approach_unobserved) return false;
  bool found = false;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const auto& p = paths[i];
    if (!p.confidence.penalized || p.confidence.first_critical >= p.node_ids.size() ||
        barrierObserved(p)) {
      continue;
    }
    const double gain = maxFrontierGain(p, p.confidence.first_critical);
    const std::size_t end =
        lastMappedBeforeBarrier(p, config_.zone_setback_m, config_.zone_max_unknown);
    if (!(gain >= config_.phi_deploy) || lengthTo(p, end) < config_.approach_min_m) continue;
    if (found && gain <= out->utility) continue;
    *out = DecisionResult{};
    out->decision = Decision::kExplore;
    out->approach = true;
    out->path_index = i;
    out->follow_end = end + 1;
    out->utility = gain;
    std::ostringstream os;
    os << "approaching path " << i << " to observe node " << p.node_ids[p.confidence.first_critical]
       << " (C " << p.node_confidence[p.confidence.first_critical]
       << ", terrain unknown), frontier gain beyond " << gain;
    out->reason = os.str();
    found = true;
  }
  return found;
}

bool DeploymentDetector::tryDeploy(const std::vector<EvaluatedPath>& paths,
                                   DecisionResult* out) const {
  bool found = false;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const auto& p = paths[i];
    if (!p.confidence.penalized || p.confidence.first_critical >= p.node_ids.size()) continue;
    const std::size_t critical = p.confidence.first_critical;
    // The zone: the last confident node before the barrier that stands on mapped terrain, so the
    // robot can drive to it. Unknown terrain reads as confident (C >= 0.984 with the shipped
    // unknown values): without this, the zone of a barrier beyond an unobserved pit floor lay
    // over the pit, and the Husky drove to its edge and stopped there.
    const std::size_t zone =
        lastMappedBeforeBarrier(p, config_.zone_setback_m, config_.zone_max_unknown);
    // A barrier is terrain the robot has observed: a critical node whose T^g is unknown (beyond
    // the elevation grid) has its C from the unknown value and from the few voxels seen there,
    // e.g. a wall's column at a distance (a false zone in tunnel_junction's hub). The robot
    // approaches it to look (tryApproach), unless it is as near as it can get.
    if (config_.approach_unobserved && !barrierObserved(p) &&
        lengthTo(p, zone) >= config_.approach_min_m) {
      continue;
    }
    const double gain = maxFrontierGain(p, critical);
    if (!(gain >= config_.phi_deploy)) continue;
    if (found && gain <= out->utility) continue;
    DecisionResult r;
    r.decision = Decision::kDeploy;
    r.path_index = i;
    r.barrier_index = zone;
    r.follow_end = zone + 1;
    for (std::size_t k = critical; k < p.node_ids.size() && k < p.is_frontier.size(); ++k) {
      if (p.is_frontier[k]) r.frontiers_beyond.push_back(p.node_ids[k]);
    }
    r.utility = gain;
    std::ostringstream os;
    os << "path " << i << " penalized at node " << p.node_ids[critical] << " (C "
       << p.node_confidence[critical] << "), frontier gain beyond " << gain << " >= phi_deploy "
       << config_.phi_deploy;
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
  if (r.decision == Decision::kExplore && r.path_index < paths.size() &&
      !paths[r.path_index].positions.empty()) {
    commitment_.goal = paths[r.path_index].positions.back();
  }
  return r;
}

DecisionResult DeploymentDetector::updateDecision(const std::vector<EvaluatedPath>& paths) {
  const DecisionResult raw = decideOnce(paths);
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
  const std::string seen = "'" + std::string(decisionName(raw.decision)) + "' seen " +
                           std::to_string(pending_cycles_) + "/" +
                           std::to_string(config_.hysteresis_cycles) + " cycles";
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
