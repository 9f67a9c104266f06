// The follow / deploy decision and its hysteresis.
#include "marsupial_explorer/planning/deployment_detector.h"

#include "marsupial_explorer/common/config_check.h"

#include <gtest/gtest.h>

#include <cmath>

namespace me {
namespace {

// A straight path of n nodes with the given node confidences; the last node is a frontier with
// gain `end_gain`.
EvaluatedPath makePath(std::uint64_t first_id, const std::vector<double>& conf, double end_gain,
                       const ConfidenceEvaluator& eval) {
  EvaluatedPath p;
  for (std::size_t i = 0; i < conf.size(); ++i) {
    p.node_ids.push_back(NodeId(first_id + i));
    p.positions.push_back(Vec3d(double(i), 0, 0));
    p.node_confidence.push_back(conf[i]);
    const bool last = i + 1 == conf.size();
    p.node_gain.push_back(last ? end_gain : 0.1);
    p.is_frontier.push_back(last);
  }
  p.length_m = double(conf.size() - 1);
  p.confidence = eval.pathConfidence(conf);
  return p;
}

class DetectorTest : public ::testing::Test {
 protected:
  DetectorTest() : eval_(confidenceConfig()) {}
  static ConfidenceConfig confidenceConfig() {
    ConfidenceConfig c;
    c.c_crit = 0.7;
    c.lambda = 1.0;
    return c;
  }
  ConfidenceEvaluator eval_;
};

TEST_F(DetectorTest, FollowsTheBestConfidentPath) {
  DeploymentDetectorConfig dc;
  dc.go_threshold = 0.8;
  const DeploymentDetector d(dc);
  const std::vector<EvaluatedPath> paths = {makePath(0, {0.9, 0.85, 0.82}, 1.0, eval_),
                                            makePath(10, {0.95, 0.95, 0.96}, 1.0, eval_),
                                            makePath(20, {0.95, 0.3, 0.9}, 2.0, eval_)};
  const auto r = d.decideOnce(paths);
  EXPECT_EQ(r.decision, Decision::kExplore);
  EXPECT_EQ(r.path_index, 1u);
}

// Nodes over unknown terrain (an unobserved pit floor) read as confident; the zone is the last
// confident node before the barrier on mapped terrain, where the robot can drive.
TEST_F(DetectorTest, TheZoneStandsOnMappedTerrain) {
  DeploymentDetectorConfig dc;
  dc.phi_deploy = 0.8;
  const DeploymentDetector d(dc);
  std::vector<EvaluatedPath> paths = {makePath(0, {0.95, 0.9, 0.99, 0.99, 0.4, 0.9}, 1.3, eval_)};
  paths[0].terrain_unknown_fraction = {0.0, 0.0, 1.0, 1.0, 0.0, 0.0};
  auto r = d.decideOnce(paths);
  ASSERT_EQ(r.decision, Decision::kDeploy) << r.reason;
  EXPECT_EQ(r.barrier_index, 1u);  // not node 3 over the unknown floor
  // Known terrain all the way: the node just before the barrier, as before.
  paths[0].terrain_unknown_fraction.assign(6, 0.0);
  r = d.decideOnce(paths);
  EXPECT_EQ(r.barrier_index, 3u);
  // Nothing known before the barrier but the root: the robot's own place.
  paths[0].terrain_unknown_fraction = {0.0, 1.0, 1.0, 1.0, 0.0, 1.0};
  r = d.decideOnce(paths);
  EXPECT_EQ(r.barrier_index, 0u);
}

// A critical node beyond the elevation map (T^g unknown) is no observed barrier: the robot drives
// along the path to its last mapped node to look, and deploys only once the barrier is mapped or
// the robot is as near as it can get. This was a false zone in tunnel_junction's hub.
TEST_F(DetectorTest, AnUnobservedBarrierIsApproachedNotDeployedAt) {
  DeploymentDetectorConfig dc;
  dc.phi_deploy = 0.8;
  std::vector<EvaluatedPath> paths = {makePath(0, {0.95, 0.9, 0.99, 0.99, 0.4, 0.9}, 1.3, eval_)};
  paths[0].terrain_unknown_fraction = {0.0, 0.0, 0.0, 0.0, 1.0, 1.0};
  // Off: a deployment along it at once, at its last mapped node.
  dc.approach.unobserved = false;
  auto r = DeploymentDetector(dc).decideOnce(paths);
  ASSERT_EQ(r.decision, Decision::kDeploy) << r.reason;
  EXPECT_EQ(r.barrier_index, 3u);
  dc.approach.unobserved = true;  // the default
  EXPECT_TRUE(DeploymentDetectorConfig{}.approach.unobserved);
  const DeploymentDetector d(dc);
  r = d.decideOnce(paths);
  ASSERT_EQ(r.decision, Decision::kExplore) << r.reason;
  EXPECT_TRUE(r.approach);
  EXPECT_EQ(r.follow_end, 4u);  // up to node 3, the last mapped one
  EXPECT_NE(r.reason.find("approaching path 0 to observe node 4"), std::string::npos) << r.reason;
  // An observed barrier elsewhere does not stop the look: the robot explores while it can.
  paths.push_back(makePath(10, {0.95, 0.9, 0.3, 0.9}, 1.0, eval_));
  paths[1].terrain_unknown_fraction.assign(4, 0.0);
  r = d.decideOnce(paths);
  EXPECT_EQ(r.decision, Decision::kExplore);
  EXPECT_EQ(r.path_index, 0u);
  // Once the terrain there is mapped, the first path is a barrier (and the better one).
  paths[0].terrain_unknown_fraction.assign(6, 0.0);
  r = d.decideOnce(paths);
  ASSERT_EQ(r.decision, Decision::kDeploy) << r.reason;
  EXPECT_EQ(r.path_index, 0u);
  EXPECT_EQ(r.barrier_index, 3u);
  EXPECT_EQ(r.follow_end, 4u);
  // Nothing mapped but the root, yet the floor rule lets the robot drive on (a start, the nodes
  // in the LiDAR's blind ring): it can get nearer, and approaches.
  paths[0].terrain_unknown_fraction = {0.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  r = d.decideOnce(paths);
  ASSERT_EQ(r.decision, Decision::kExplore) << r.reason;
  EXPECT_TRUE(r.approach);
  EXPECT_EQ(r.follow_end, 4u);
  // The floor rule stops it at the root: it cannot get nearer, so the barrier counts as seen.
  paths[0].drivable_m = 0.5;
  r = d.decideOnce(paths);
  ASSERT_EQ(r.decision, Decision::kDeploy) << r.reason;
  EXPECT_EQ(r.path_index, 0u);
  EXPECT_EQ(r.barrier_index, 0u);
  // A confident path is still followed whole.
  paths.push_back(makePath(20, {0.95, 0.95, 0.96}, 1.0, eval_));
  r = d.decideOnce(paths);
  ASSERT_EQ(r.decision, Decision::kExplore);
  EXPECT_FALSE(r.approach);
  EXPECT_EQ(r.path_index, 2u);
  EXPECT_EQ(r.follow_end, 3u);
}

// An approach is taken when no path is confident. Once the robot is on it, it competes with the
// confident paths on utility: a valuable barrier ahead is not left for the first confident path
// elsewhere (in stairs_gallery, the pit branch behind the Husky), but a much better one wins.
TEST_F(DetectorTest, TheApproachBeingFollowedCompetesWithConfidentPaths) {
  DeploymentDetectorConfig dc;
  dc.phi_deploy = 0.8;
  // Path 0: critical node 4 unmapped, frontier gain 1.3 beyond it, 5 m long; mean C 0.8767.
  const EvaluatedPath approach = [&] {
    EvaluatedPath p = makePath(0, {0.99, 0.99, 0.99, 0.99, 0.4, 0.9}, 1.3, eval_);
    p.terrain_unknown_fraction = {0.0, 0.0, 0.0, 0.0, 1.0, 1.0};
    return p;
  }();
  // Path 1: confident, to a poor frontier: 4·0.99 + 0.5·0.2 − 0.02·2 = 4.02.
  const EvaluatedPath poor = makePath(10, {0.99, 0.99, 0.99}, 0.2, eval_);
  // Path 2: confident, to as good a frontier, 2 m long: 4·0.99 + 0.5·1.3 − 0.02·2 = 4.57.
  const EvaluatedPath good = makePath(20, {0.99, 0.99, 0.99}, 1.3, eval_);
  // Not on it yet: any confident path comes first.
  EXPECT_EQ(DeploymentDetector(dc).decideOnce({approach, poor}).path_index, 1u);
  DeploymentDetector d(dc);
  auto r = d.update({approach});
  ASSERT_EQ(r.decision, Decision::kExplore) << r.reason;
  EXPECT_TRUE(r.approach);
  // On it: 4·0.8767 + 0.5·1.3 − 0.02·5 + w_commit 0.2 = 4.2567 beats the poor path...
  r = d.update({approach, poor});
  EXPECT_TRUE(r.approach);
  EXPECT_EQ(r.path_index, 0u);
  EXPECT_NEAR(r.utility, 4.0 * 5.26 / 6.0 + 0.65 - 0.1 + 0.2, 1e-9);
  // ...but not the good one.
  r = d.update({approach, poor, good});
  EXPECT_FALSE(r.approach);
  EXPECT_EQ(r.path_index, 2u);
}

// The zone keeps zone_setback_m of path before the first critical node: that node's footprint holds
// the edge anywhere within half its length, and the parked robot needs room of its own.
TEST_F(DetectorTest, TheZoneKeepsItsSetbackFromTheBarrier) {
  DeploymentDetectorConfig dc;
  dc.phi_deploy = 0.8;
  dc.zone.setback_m = 1.0;
  std::vector<EvaluatedPath> paths = {
      makePath(0, {0.95, 0.9, 0.9, 0.9, 0.9, 0.9, 0.9, 0.4, 0.9}, 1.3, eval_)};
  for (std::size_t i = 0; i < paths[0].positions.size(); ++i) {
    paths[0].positions[i] = Vec3d(0.25 * double(i), 0, 0);  // nodes every 0.25 m
  }
  auto r = DeploymentDetector(dc).decideOnce(paths);
  ASSERT_EQ(r.decision, Decision::kDeploy) << r.reason;
  EXPECT_EQ(r.barrier_index, 3u);  // 1.0 m before node 7
  EXPECT_EQ(r.follow_end, 4u);
  dc.zone.setback_m = 0.0;  // the node just before the barrier
  EXPECT_EQ(DeploymentDetector(dc).decideOnce(paths).barrier_index, 6u);
  dc.zone.setback_m = 5.0;  // more than the path: the robot's own place
  EXPECT_EQ(DeploymentDetector(dc).decideOnce(paths).barrier_index, 0u);
  dc.zone.setback_m = -0.1;
  EXPECT_THROW(DeploymentDetector{dc}, ConfigError);
}

// A node half over the unseen floor below a pit's rim reads as drivable from its rim half; the
// zone needs a footprint that is mostly mapped.
TEST_F(DetectorTest, TheZoneStandsOnAMostlyMappedFootprint) {
  DeploymentDetectorConfig dc;
  dc.phi_deploy = 0.8;
  dc.zone.setback_m = 0.0;
  dc.zone.max_unknown = 0.3;
  std::vector<EvaluatedPath> paths = {makePath(0, {0.95, 0.9, 0.99, 0.99, 0.4, 0.9}, 1.3, eval_)};
  paths[0].terrain_unknown_fraction = {0.0, 0.1, 0.2, 0.5, 0.0, 0.0};
  auto r = DeploymentDetector(dc).decideOnce(paths);
  ASSERT_EQ(r.decision, Decision::kDeploy) << r.reason;
  EXPECT_EQ(r.barrier_index, 2u);  // not node 3, half unmapped
  dc.zone.max_unknown = 0.5;
  EXPECT_EQ(DeploymentDetector(dc).decideOnce(paths).barrier_index, 3u);
  dc.zone.max_unknown = 1.5;
  EXPECT_THROW(DeploymentDetector{dc}, ConfigError);
}

// A zone over a pit's rim: the rim half of its footprint reads as drivable, but the floor under
// the path ends 0.25 m past it. The Husky parked there would have its front over the drop, so the
// zone stays within the path's drivable length (the observed-floor rule: the floor's end less
// its 0.8 m clearance); so does an approach's end.
TEST_F(DetectorTest, TheZoneStaysWithinThePathsDrivableLength) {
  DeploymentDetectorConfig dc;
  dc.phi_deploy = 0.8;
  dc.zone.setback_m = 0.0;
  EXPECT_DOUBLE_EQ(FloorRuleConfig{}.clearance_m, 0.8);
  std::vector<EvaluatedPath> paths = {makePath(0, {0.95, 0.9, 0.99, 0.99, 0.4, 0.9}, 1.3, eval_)};
  paths[0].drivable_m = 3.25 - 0.8;  // nodes 1 m apart: node 2 is within it, node 3 is not
  auto r = DeploymentDetector(dc).decideOnce(paths);
  ASSERT_EQ(r.decision, Decision::kDeploy) << r.reason;
  EXPECT_EQ(r.barrier_index, 2u);
  EXPECT_EQ(r.follow_end, 3u);
  paths[0].drivable_m = 3.25 - 1.3;
  EXPECT_EQ(DeploymentDetector(dc).decideOnce(paths).barrier_index, 1u);
  paths[0].drivable_m = std::numeric_limits<double>::infinity();  // the floor does not end
  EXPECT_EQ(DeploymentDetector(dc).decideOnce(paths).barrier_index, 3u);
  // The floor ends beyond the barrier's node by more than the clearance: no effect.
  paths[0].drivable_m = 4.9 - 0.8;
  EXPECT_EQ(DeploymentDetector(dc).decideOnce(paths).barrier_index, 3u);
  // No floor before the clearance at all: the robot's own place.
  paths[0].drivable_m = 0.5 - 0.8;
  EXPECT_EQ(DeploymentDetector(dc).decideOnce(paths).barrier_index, 0u);
  // An approach to an unobserved barrier stops short of the floor's end as well.
  paths[0].terrain_unknown_fraction = {0.0, 0.0, 0.0, 0.0, 1.0, 1.0};
  paths[0].drivable_m = 3.5 - 0.8;
  r = DeploymentDetector(dc).decideOnce(paths);
  ASSERT_EQ(r.decision, Decision::kExplore) << r.reason;
  EXPECT_TRUE(r.approach);
  EXPECT_EQ(r.follow_end, 3u);  // up to node 2, 1.5 m before the floor's end
}

// The observed-floor rule on a confident path: it is driven only to its drivable length; once
// that is nearer than approach_min_m the robot cannot look closer, and the floor's end (on
// unobserved floor, with frontiers beyond) is a barrier to deploy at.
TEST_F(DetectorTest, AConfidentPathIsDrivenOnlyOverObservedFloor) {
  DeploymentDetectorConfig dc;
  dc.phi_deploy = 0.8;
  dc.zone.setback_m = 0.0;
  std::vector<EvaluatedPath> paths = {
      makePath(0, {0.99, 0.99, 0.99, 0.99, 0.99, 0.99}, 1.3, eval_)};
  ASSERT_FALSE(paths[0].confidence.penalized);
  // The floor ends 3.6 m along (unobserved), its last footprint over it from node 3 on.
  paths[0].floor_end.at_m = 3.6;
  paths[0].floor_end.kind = FloorEnd::Kind::kUnobserved;
  paths[0].drivable_m = 3.6 - 0.8;
  paths[0].floor_barrier = 3;
  auto r = DeploymentDetector(dc).decideOnce(paths);
  ASSERT_EQ(r.decision, Decision::kExplore) << r.reason;
  EXPECT_FALSE(r.approach);
  EXPECT_EQ(r.follow_end, 3u);  // nodes 0-2: node 2 is 2 m along, within 2.8 m
  // The robot stands 0.9 m from the floor's end: no nearer look, a barrier with frontiers beyond.
  paths[0].floor_end.at_m = 0.9;
  paths[0].drivable_m = 0.1;
  paths[0].floor_barrier = 0 + 1;
  r = DeploymentDetector(dc).decideOnce(paths);
  ASSERT_EQ(r.decision, Decision::kDeploy) << r.reason;
  EXPECT_EQ(r.barrier_index, 0u);
  EXPECT_EQ(r.follow_end, 1u);
  EXPECT_NE(r.reason.find("floor ends"), std::string::npos) << r.reason;
  // Nothing worth a deployment beyond: no path at all.
  dc.phi_deploy = 1.5;
  EXPECT_EQ(DeploymentDetector(dc).decideOnce(paths).decision, Decision::kNoPath);
}

TEST_F(DetectorTest, DeploysAtTheLastConfidentNodeBeforeTheBarrier) {
  DeploymentDetectorConfig dc;
  dc.phi_deploy = 0.8;
  const DeploymentDetector d(dc);
  // Path 0: barrier at node index 3 (C 0.4), valuable frontier beyond. Path 1: low-value frontier.
  const std::vector<EvaluatedPath> paths = {
      makePath(0, {0.95, 0.9, 0.9, 0.4, 0.5, 0.9}, 1.3, eval_),
      makePath(10, {0.95, 0.2, 0.9}, 0.3, eval_)};
  const auto r = d.decideOnce(paths);
  ASSERT_EQ(r.decision, Decision::kDeploy) << r.reason;
  EXPECT_EQ(r.path_index, 0u);
  EXPECT_EQ(r.barrier_index, 2u);
  EXPECT_EQ(r.frontiers_beyond, std::vector<NodeId>{NodeId(5)});
  EXPECT_NE(r.reason.find("penalized at node 3"), std::string::npos) << r.reason;
}

TEST_F(DetectorTest, NoPathWhenNothingIsConfidentOrValuable) {
  const DeploymentDetector d(DeploymentDetectorConfig{});
  EXPECT_EQ(d.decideOnce({}).decision, Decision::kNoPath);
  EXPECT_EQ(d.decideOnce({makePath(0, {0.9, 0.3, 0.9}, 0.2, eval_)}).decision, Decision::kNoPath);
}

TEST_F(DetectorTest, HysteresisNeedsConsecutiveCyclesToSwitch) {
  DeploymentDetectorConfig dc;
  dc.hysteresis_cycles = 3;
  const auto good = makePath(0, {0.95, 0.95, 0.95}, 1.0, eval_);
  const auto blocked = makePath(10, {0.95, 0.9, 0.3, 0.9}, 1.5, eval_);
  const std::vector<EvaluatedPath> both = {good, blocked};
  const std::vector<EvaluatedPath> only_blocked = {blocked};

  // Leaving "no path" for exploring needs no confirmation.
  DeploymentDetector a(dc);
  EXPECT_EQ(a.update(both).decision, Decision::kExplore);
  // A deployment always does: the robot waits, stopped, until 3 consecutive cycles agree.
  const auto waiting = a.update(only_blocked);
  EXPECT_EQ(waiting.decision, Decision::kNoPath);
  EXPECT_NE(waiting.reason.find("waiting for a deployment to be confirmed ('deploy' seen 1/3"),
            std::string::npos)
      << waiting.reason;
  EXPECT_EQ(a.update(only_blocked).decision, Decision::kNoPath);
  EXPECT_EQ(a.update(only_blocked).decision, Decision::kDeploy);

  // A deployment seen in fewer consecutive cycles is never declared: a cycle whose paths hold
  // nothing worth a deployment breaks the streak.
  const std::vector<EvaluatedPath> worthless = {makePath(20, {0.95, 0.3, 0.9}, 0.2, eval_)};
  DeploymentDetector flicker(dc);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(flicker.update(only_blocked).decision, Decision::kNoPath);
    EXPECT_EQ(flicker.update(only_blocked).decision, Decision::kNoPath);
    EXPECT_EQ(flicker.update(worthless).decision, Decision::kNoPath);
  }
  // A cycle with no candidate path at all neither confirms nor breaks it (at a pit's rim the
  // paths over it come and go with G_L's samples).
  DeploymentDetector rim(dc);
  EXPECT_EQ(rim.update(only_blocked).decision, Decision::kNoPath);
  const auto gap = rim.update({});
  EXPECT_EQ(gap.decision, Decision::kNoPath);
  EXPECT_NE(gap.reason.find("no candidate paths this cycle; 'deploy' seen 1/3"), std::string::npos)
      << gap.reason;
  EXPECT_EQ(rim.update(only_blocked).decision, Decision::kNoPath);
  EXPECT_EQ(rim.update({}).decision, Decision::kNoPath);
  EXPECT_EQ(rim.update({}).decision, Decision::kNoPath);
  EXPECT_EQ(rim.update(only_blocked).decision, Decision::kDeploy);

  // A decision that can still be held changes only after 3 consecutive cycles agree.
  DeploymentDetector b(dc);
  EXPECT_EQ(b.update(only_blocked).decision, Decision::kNoPath);
  EXPECT_EQ(b.update(only_blocked).decision, Decision::kNoPath);
  EXPECT_EQ(b.update(only_blocked).decision, Decision::kDeploy);
  const auto held = b.update(both);
  EXPECT_EQ(held.decision, Decision::kDeploy);
  EXPECT_NE(held.reason.find("(held; 'explore' seen 1/3 cycles)"), std::string::npos)
      << held.reason;
  EXPECT_EQ(b.update(both).decision, Decision::kDeploy);
  EXPECT_EQ(b.update(only_blocked).decision, Decision::kDeploy);  // the streak is broken
  EXPECT_EQ(b.update(both).decision, Decision::kDeploy);
  EXPECT_EQ(b.update(both).decision, Decision::kDeploy);
  EXPECT_EQ(b.update(both).decision, Decision::kExplore);  // third consecutive cycle
  EXPECT_EQ(b.current(), Decision::kExplore);
}

// A deployment in force holds through cycles without a single candidate path (held-out world 2001:
// at the foot of the stairs the zone was dropped for "no candidate paths" and the robot sent to
// reposition, 13 times): the robot drives on to its zone along the path it was declared on.
TEST_F(DetectorTest, ADeploymentHoldsThroughCyclesWithoutCandidatePaths) {
  DeploymentDetectorConfig dc;
  const auto blocked = makePath(10, {0.95, 0.95, 0.2, 0.9}, 0.8, eval_);
  DeploymentDetector d(dc);
  for (int i = 0; i < 3; ++i) d.update({blocked});
  ASSERT_EQ(d.current(), Decision::kDeploy);
  ASSERT_NE(d.heldPath(), nullptr);
  for (int i = 0; i < 5; ++i) {
    const auto gap = d.update({});
    EXPECT_EQ(gap.decision, Decision::kDeploy) << gap.reason;
    EXPECT_TRUE(gap.held);
    EXPECT_EQ(gap.barrier_index, 1u);  // the zone before the critical node, as declared
    EXPECT_NE(gap.reason.find("deployment held (no candidate paths this cycle)"), std::string::npos)
        << gap.reason;
    ASSERT_NE(d.heldPath(), nullptr);
    EXPECT_EQ(d.heldPath()->node_ids, blocked.node_ids);
  }
  // Paths again: the deployment is this cycle's, not a held one.
  const auto again = d.update({blocked});
  EXPECT_EQ(again.decision, Decision::kDeploy);
  EXPECT_FALSE(again.held);
  // A cycle whose paths support nothing refutes it at once, and nothing is held any more.
  const auto none = d.update({makePath(20, {0.2, 0.2}, 0.1, eval_)});
  EXPECT_EQ(none.decision, Decision::kNoPath);
  EXPECT_EQ(d.heldPath(), nullptr);
  EXPECT_EQ(d.update({}).decision, Decision::kNoPath);
}

// Two frontiers of about the same utility: the one followed last cycle keeps being chosen.
TEST_F(DetectorTest, StaysWithTheGoalItFollowedLastCycle) {
  DeploymentDetectorConfig dc;
  auto ending_at = [&](double y, double gain) {
    auto p = makePath(0, {0.95, 0.95, 0.95}, gain, eval_);
    p.positions.back() = Vec3d(2, y, 0);
    return p;
  };
  DeploymentDetector d(dc);
  // Cycle 1: the left frontier is a little better.
  auto r = d.update({ending_at(5, 0.80), ending_at(-5, 0.75)});
  ASSERT_EQ(r.decision, Decision::kExplore);
  EXPECT_EQ(r.path_index, 0u);
  ASSERT_TRUE(d.commitment().goal.has_value());
  EXPECT_TRUE(d.commitment().goal->isApprox(Vec3d(2, 5, 0)));
  // Cycle 2: a fresh graph rates the right one a little better; the left one (0.5 m from the
  // goal) is kept.
  r = d.update({ending_at(5.5, 0.75), ending_at(-5, 0.85)});
  EXPECT_EQ(r.path_index, 0u) << r.reason;
  // A much better frontier (by more than w_commit) wins.
  r = d.update({ending_at(5.5, 0.75), ending_at(-5, 0.75 + 2.0 * dc.w_commit / dc.w_gain)});
  EXPECT_EQ(r.path_index, 1u) << r.reason;
  // Without commitment the second cycle would have turned back.
  dc.w_commit = 0.0;
  DeploymentDetector free(dc);
  free.update({ending_at(5, 0.80), ending_at(-5, 0.75)});
  EXPECT_EQ(free.update({ending_at(5.5, 0.75), ending_at(-5, 0.85)}).path_index, 1u);
}

}  // namespace
}  // namespace me
