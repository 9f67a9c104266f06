// The parts of the deployment decision on their own, against hand-computed answers: where a zone
// may stand (zone_placement.h), when the robot approaches a barrier instead of deploying
// (approach_policy.h), and what the robot is sent along and steers to (followed_path.h).
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/planning/approach_policy.h"
#include "marsupial_explorer/planning/deployment_detector.h"
#include "marsupial_explorer/planning/followed_path.h"
#include "marsupial_explorer/planning/zone_placement.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>

namespace me {
namespace {

// A straight path of n nodes `spacing` apart along x, ids from 0, all mapped, not penalized.
EvaluatedPath straightPath(std::size_t n, double spacing) {
  EvaluatedPath p;
  for (std::size_t i = 0; i < n; ++i) {
    p.node_ids.push_back(NodeId(i));
    p.positions.push_back(Vec3d(spacing * double(i), 0, 0));
  }
  p.length_m = spacing * double(n - 1);
  return p;
}

// The path penalized at node `critical`.
EvaluatedPath penalizedAt(EvaluatedPath p, std::size_t critical) {
  p.confidence.penalized = true;
  p.confidence.first_critical = critical;
  return p;
}

// The parameter a ConfigError names, or "" when `f` does not throw one.
template <typename F>
std::string rejectedParameter(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.parameter();
  }
  return "";
}

// ---- Zone placement ----

TEST(ZonePlacement, TheBarrierIsTheFirstCriticalNodeElseTheFloorsEnd) {
  EvaluatedPath p = straightPath(6, 1.0);
  EXPECT_EQ(barrierIndex(p), EvaluatedPath::kNoNode);  // neither
  p.floor_barrier = 4;
  EXPECT_EQ(barrierIndex(p), 4u);                  // the floor ends at node 4
  EXPECT_EQ(barrierIndex(penalizedAt(p, 2)), 2u);  // the critical node comes first
  EXPECT_EQ(barrierIndex(penalizedAt(p, 5)), 5u);  // even past the floor's end
  // Indices beyond the path do not count.
  EXPECT_EQ(barrierIndex(penalizedAt(p, 6)), 4u);
  p.floor_barrier = 6;
  EXPECT_EQ(barrierIndex(p), EvaluatedPath::kNoNode);
}

TEST(ZonePlacement, MappedEnoughNeedsSomeTerrainAndAtMostMaxUnknown) {
  EvaluatedPath p = straightPath(4, 1.0);
  EXPECT_TRUE(mappedEnough(p, 2, 0.0));  // no fractions given: all mapped
  p.terrain_unknown_fraction = {0.0, 0.3, 1.0};
  EXPECT_TRUE(mappedEnough(p, 0, 0.0));
  EXPECT_FALSE(mappedEnough(p, 1, 0.29));
  EXPECT_TRUE(mappedEnough(p, 1, 0.3));
  EXPECT_FALSE(mappedEnough(p, 2, 1.0));  // T^g unknown: never, whatever max_unknown
  EXPECT_TRUE(mappedEnough(p, 3, 0.0));   // past the fractions given
}

// Nodes every 0.25 m, barrier at node 7 (1.75 m): the zone is the last node with at least
// setback_m of path before the barrier.
TEST(ZonePlacement, TheZoneKeepsItsSetback) {
  const EvaluatedPath p = straightPath(9, 0.25);
  ZonePlacementConfig c;
  c.setback_m = 0.0;
  EXPECT_EQ(lastMappedBeforeBarrier(p, 7, c), 6u);  // the node just before
  c.setback_m = 0.25;
  EXPECT_EQ(lastMappedBeforeBarrier(p, 7, c), 6u);  // 0.25 m before: exactly enough
  c.setback_m = 0.3;
  EXPECT_EQ(lastMappedBeforeBarrier(p, 7, c), 5u);
  c.setback_m = 1.0;
  EXPECT_EQ(lastMappedBeforeBarrier(p, 7, c), 3u);  // 0.75 m along, 1.0 m before node 7
  EXPECT_EQ(ZonePlacementConfig{}.setback_m, 0.5);
  EXPECT_EQ(lastMappedBeforeBarrier(p, 7, ZonePlacementConfig{}), 5u);
}

TEST(ZonePlacement, TheZoneStandsOnAMostlyMappedFootprint) {
  EvaluatedPath p = straightPath(6, 1.0);
  p.terrain_unknown_fraction = {0.0, 0.1, 0.2, 0.5, 0.0, 0.0};
  ZonePlacementConfig c;
  c.setback_m = 0.0;
  EXPECT_EQ(ZonePlacementConfig{}.max_unknown, 1.0);  // off by default
  EXPECT_EQ(lastMappedBeforeBarrier(p, 4, c), 3u);
  c.max_unknown = 0.3;
  EXPECT_EQ(lastMappedBeforeBarrier(p, 4, c), 2u);  // not node 3, half unmapped
  c.max_unknown = 0.0;
  EXPECT_EQ(lastMappedBeforeBarrier(p, 4, c), 0u);  // nodes 1-3 all have unmapped cells
  // Unknown T^g (fraction 1) is skipped whatever max_unknown.
  p.terrain_unknown_fraction = {0.0, 0.0, 1.0, 1.0, 0.0, 0.0};
  c.max_unknown = 1.0;
  EXPECT_EQ(lastMappedBeforeBarrier(p, 4, c), 1u);
}

// Nodes 1 m apart, barrier at node 4: the zone is within the drivable length from the root.
TEST(ZonePlacement, TheZoneStaysWithinTheDrivableLength) {
  EvaluatedPath p = straightPath(6, 1.0);
  ZonePlacementConfig c;
  c.setback_m = 0.0;
  EXPECT_EQ(lastMappedBeforeBarrier(p, 4, c), 3u);  // +infinity: the floor does not end
  p.drivable_m = 3.0;
  EXPECT_EQ(lastMappedBeforeBarrier(p, 4, c), 3u);  // node 3 is exactly 3 m along
  p.drivable_m = 2.99;
  EXPECT_EQ(lastMappedBeforeBarrier(p, 4, c), 2u);
  p.drivable_m = 1.5;
  EXPECT_EQ(lastMappedBeforeBarrier(p, 4, c), 1u);
  p.drivable_m = -0.3;  // no floor before the clearance: the robot's own place
  EXPECT_EQ(lastMappedBeforeBarrier(p, 4, c), 0u);
  p.drivable_m = std::numeric_limits<double>::quiet_NaN();  // unknown: never within
  EXPECT_EQ(lastMappedBeforeBarrier(p, 4, c), 0u);
}

TEST(ZonePlacement, TheRootWhenNothingElseQualifies) {
  EvaluatedPath p = straightPath(6, 1.0);
  ZonePlacementConfig c;
  EXPECT_EQ(lastMappedBeforeBarrier(p, 0, c), 0u);  // the barrier is the root
  c.setback_m = 0.0;
  EXPECT_EQ(lastMappedBeforeBarrier(p, 1, c), 0u);  // the only node before it
  c.setback_m = 10.0;                               // more than the path
  EXPECT_EQ(lastMappedBeforeBarrier(p, 5, c), 0u);
  c.setback_m = 0.0;
  p.terrain_unknown_fraction = {1.0, 1.0, 1.0, 1.0, 1.0, 1.0};  // even an unmapped root
  EXPECT_EQ(lastMappedBeforeBarrier(p, 5, c), 0u);
}

TEST(ZonePlacement, ValidateNamesTheYamlKeys) {
  ZonePlacementConfig c;
  EXPECT_NO_THROW(c.validate());
  c.setback_m = -0.1;
  EXPECT_EQ(rejectedParameter([&] { c.validate(); }), "zone_setback_m");
  c = ZonePlacementConfig{};
  c.max_unknown = 1.5;
  EXPECT_EQ(rejectedParameter([&] { c.validate(); }), "zone_max_unknown");
  c.max_unknown = -0.1;
  EXPECT_EQ(rejectedParameter([&] { c.validate(); }), "zone_max_unknown");
}

// ---- Approach policy ----

TEST(ApproachPolicy, ABarrierIsObservedWhereItsTerrainOrTheFloorsEndIs) {
  EvaluatedPath p = penalizedAt(straightPath(6, 1.0), 4);
  EXPECT_TRUE(barrierObserved(p, 4));  // no fractions: mapped
  p.terrain_unknown_fraction = {0.0, 0.0, 0.0, 0.0, 0.99, 1.0};
  EXPECT_TRUE(barrierObserved(p, 4));  // some cells mapped: T^g is finite
  p.terrain_unknown_fraction[4] = 1.0;
  EXPECT_FALSE(barrierObserved(p, 4));  // beyond the elevation map
  // The floor ends at the node at an observed drop or rise: observed, mapped or not.
  p.floor_barrier = 4;
  p.floor_end.kind = FloorEnd::Kind::kDrop;
  EXPECT_TRUE(barrierObserved(p, 4));
  p.floor_end.kind = FloorEnd::Kind::kRise;
  EXPECT_TRUE(barrierObserved(p, 4));
  p.floor_end.kind = FloorEnd::Kind::kUnobserved;
  EXPECT_FALSE(barrierObserved(p, 4));
  // A floor's end on unobserved floor is never observed.
  EvaluatedPath q = straightPath(6, 1.0);
  q.floor_barrier = 3;
  q.floor_end.kind = FloorEnd::Kind::kUnobserved;
  EXPECT_FALSE(barrierObserved(q, 3));
}

// Barrier node 4 unmapped; nodes 1 m apart: the nearest node before it the robot may drive to
// (node 3 with no setback) is 3 m along.
TEST(ApproachPolicy, AnUnobservedBarrierIsApproachedWhileTheRobotCanGetNearer) {
  EvaluatedPath p = penalizedAt(straightPath(6, 1.0), 4);
  p.terrain_unknown_fraction = {0.0, 0.0, 0.0, 0.0, 1.0, 1.0};
  ZonePlacementConfig zone;
  zone.setback_m = 0.0;
  ApproachPolicyConfig c;
  EXPECT_TRUE(c.unobserved);  // the defaults
  EXPECT_EQ(c.min_m, 1.0);
  EXPECT_TRUE(mustApproach(p, 4, zone, c));
  p.drivable_m = 1.0;
  EXPECT_TRUE(mustApproach(p, 4, zone, c));  // to node 1, 1 m along: exactly min_m
  p.drivable_m = 0.5;
  EXPECT_FALSE(mustApproach(p, 4, zone, c));  // only the root: as near as it gets
  p.drivable_m = std::numeric_limits<double>::infinity();
  zone.setback_m = 3.5;
  EXPECT_FALSE(mustApproach(p, 4, zone, c));  // the setback leaves only the root
  zone.setback_m = 0.0;
  c.min_m = 3.0;
  EXPECT_TRUE(mustApproach(p, 4, zone, c));
  c.min_m = 3.5;
  EXPECT_FALSE(mustApproach(p, 4, zone, c));
  c = ApproachPolicyConfig{};
  c.unobserved = false;  // off: deploy at once
  EXPECT_FALSE(mustApproach(p, 4, zone, c));
  // Observed: nothing to look at.
  p.terrain_unknown_fraction[4] = 0.5;
  EXPECT_FALSE(mustApproach(p, 4, zone, ApproachPolicyConfig{}));
}

// At a start the nodes around the robot stand in its LiDAR's blind ring: their cells are
// unmapped, so no zone stands before the barrier but the root, yet the floor rule lets the
// robot drive there (it skips the unseen floor under and around a robot that has not moved).
// The robot can get nearer: it approaches, to the nearest drivable node, and does not deploy.
TEST(ApproachPolicy, UnmappedNodesTheFloorRuleAllowsAreANearerLook) {
  EvaluatedPath p = penalizedAt(straightPath(6, 1.0), 4);
  p.terrain_unknown_fraction = {1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  ZonePlacementConfig zone;
  zone.setback_m = 0.5;
  EXPECT_EQ(lastMappedBeforeBarrier(p, 4, zone), 0u);
  EXPECT_EQ(nearestDrivableBeforeBarrier(p, 4, zone), 3u);
  const ApproachPolicyConfig c;
  EXPECT_TRUE(mustApproach(p, 4, zone, c));
  ASSERT_TRUE(approachEnd(p, c, zone).has_value());
  EXPECT_EQ(*approachEnd(p, c, zone), 3u);
  // Where the floor rule stops the robot at the root, it deploys (as near as it gets).
  p.drivable_m = 0.5;
  EXPECT_EQ(nearestDrivableBeforeBarrier(p, 4, zone), 0u);
  EXPECT_FALSE(mustApproach(p, 4, zone, c));
}

TEST(ApproachPolicy, TheApproachEndsAtTheNearestDrivableNodeBeforeTheBarrier) {
  EvaluatedPath p = straightPath(6, 1.0);
  p.terrain_unknown_fraction = {0.0, 0.0, 0.0, 0.0, 1.0, 1.0};
  ZonePlacementConfig zone;
  zone.setback_m = 0.0;
  const ApproachPolicyConfig c;
  EXPECT_FALSE(approachEnd(p, c, zone).has_value());  // not penalized
  p = penalizedAt(p, 4);
  ASSERT_TRUE(approachEnd(p, c, zone).has_value());
  EXPECT_EQ(*approachEnd(p, c, zone), 3u);
  zone.setback_m = 1.5;  // the zone placement's setback applies to the approach's end
  EXPECT_EQ(*approachEnd(p, c, zone), 2u);
  zone.setback_m = 0.0;
  p.drivable_m = 2.5;  // and its drivable length
  EXPECT_EQ(*approachEnd(p, c, zone), 2u);
  p.drivable_m = 0.5;  // only the root is drivable: no nearer look
  EXPECT_FALSE(approachEnd(p, c, zone).has_value());
  p.drivable_m = std::numeric_limits<double>::infinity();
  p.terrain_unknown_fraction[4] = 0.0;  // observed: deploy, do not approach
  EXPECT_FALSE(approachEnd(p, c, zone).has_value());
  EXPECT_FALSE(approachEnd(penalizedAt(p, 6), c, zone).has_value());  // beyond the path
}

// A confident path driven only to nodes [0, end): nodes 1 m apart.
TEST(ApproachPolicy, NoNearerLookOnceTheDrivablePartIsShorterThanMinM) {
  const EvaluatedPath p = straightPath(6, 1.0);
  ApproachPolicyConfig c;
  EXPECT_FALSE(noNearerLook(p, 6, c));  // driven whole
  EXPECT_FALSE(noNearerLook(p, 3, c));  // to node 2, 2 m along
  EXPECT_FALSE(noNearerLook(p, 2, c));  // to node 1, exactly min_m
  EXPECT_TRUE(noNearerLook(p, 1, c));   // only the root
  c.min_m = 2.5;
  EXPECT_TRUE(noNearerLook(p, 3, c));
  c.unobserved = false;  // not the approach switch's business
  EXPECT_TRUE(noNearerLook(p, 3, c));
}

TEST(ApproachPolicy, ValidateNamesTheYamlKey) {
  ApproachPolicyConfig c;
  EXPECT_NO_THROW(c.validate());
  c.min_m = 0.0;
  EXPECT_NO_THROW(c.validate());
  c.min_m = -1.0;
  EXPECT_EQ(rejectedParameter([&] { c.validate(); }), "approach_min_m");
}

// The detector's config validates its parts, with the same names as before the split.
TEST(DetectorConfig, ValidatesTheZoneAndApproachConfigs) {
  DeploymentDetectorConfig dc;
  EXPECT_NO_THROW(dc.validate());
  dc.approach.min_m = -1.0;
  EXPECT_EQ(rejectedParameter([&] { DeploymentDetector d(dc); }), "approach_min_m");
  dc = DeploymentDetectorConfig{};
  dc.zone.setback_m = -1.0;
  EXPECT_EQ(rejectedParameter([&] { dc.validate(); }), "zone_setback_m");
  dc = DeploymentDetectorConfig{};
  dc.zone.max_unknown = 2.0;
  EXPECT_EQ(rejectedParameter([&] { dc.validate(); }), "zone_max_unknown");
}

// ---- What the robot is sent along ----

// A cycle with two candidate paths of 5 nodes 1 m apart (path 1 offset in y).
PlanResult twoPathCycle() {
  PlanResult r;
  r.paths = {straightPath(5, 1.0), straightPath(5, 1.0)};
  for (Vec3d& v : r.paths[1].positions) v.y() = 2.0;
  r.status = PlannerStatus::kExploring;
  r.decision.decision = Decision::kExplore;
  r.decision.path_index = 1;
  r.decision.follow_end = 5;
  return r;
}

TEST(FollowedPath, TheDecidedPathUpToFollowEnd) {
  PlanResult r = twoPathCycle();
  EXPECT_EQ(followedPath(r), r.paths[1].positions);  // whole
  r.decision.follow_end = 3;                         // the drivable part, or an approach
  const Path3d three = followedPath(r);
  ASSERT_EQ(three.size(), 3u);
  EXPECT_TRUE(three.back().isApprox(Vec3d(2, 2, 0)));
  r.decision.follow_end = 99;  // never past the path
  EXPECT_EQ(followedPath(r).size(), 5u);
  // The way to a zone: the path up to it.
  r.status = PlannerStatus::kDeployment;
  r.decision.decision = Decision::kDeploy;
  r.decision.path_index = 0;
  r.decision.barrier_index = 1;
  r.decision.follow_end = 2;
  const Path3d to_zone = followedPath(r);
  ASSERT_EQ(to_zone.size(), 2u);
  EXPECT_TRUE(to_zone.back().isApprox(Vec3d(1, 0, 0)));
}

TEST(FollowedPath, RepositioningWins) {
  PlanResult r = twoPathCycle();
  const Path3d along_global = {Vec3d(0, 0, 0), Vec3d(-1, 0, 0), Vec3d(-2, -1, 0)};
  r.repositioning = along_global;
  EXPECT_EQ(followedPath(r), r.paths[1].positions);  // not repositioning: the decision's path
  r.status = PlannerStatus::kRepositioning;
  EXPECT_EQ(followedPath(r), along_global);
  r.decision.decision = Decision::kNoPath;
  EXPECT_EQ(followedPath(r), along_global);
  r.repositioning.reset();  // repositioning without a path: nothing to drive
  EXPECT_TRUE(followedPath(r).empty());
}

TEST(FollowedPath, EmptyWithoutAPathOrOnceHandedOff) {
  PlanResult r = twoPathCycle();
  r.decision.path_index = 2;  // no such path
  EXPECT_TRUE(followedPath(r).empty());
  r = twoPathCycle();
  r.decision.decision = Decision::kNoPath;
  EXPECT_TRUE(followedPath(r).empty());
  EXPECT_TRUE(followedPath(PlanResult()).empty());  // a cycle that planned nothing
  // Handed off: the carrier holds, even along a decided or a repositioning path.
  r = twoPathCycle();
  EXPECT_TRUE(followedPath(r, true).empty());
  r.status = PlannerStatus::kRepositioning;
  r.repositioning = Path3d{Vec3d(0, 0, 0), Vec3d(1, 0, 0)};
  EXPECT_TRUE(followedPath(r, true).empty());
  EXPECT_EQ(followedPath(r, false).size(), 2u);
}

// Poses at x = 0, 0.5, 1.0, 2.0, 4.0: 0.5, 1.0, 2.0 and 4.0 m along.
TEST(Waypoint, TheFirstPoseAtLeastTheLookaheadAlongElseTheLast) {
  const Path3d path = {Vec3d(0, 0, 0), Vec3d(0.5, 0, 0), Vec3d(1, 0, 0), Vec3d(2, 0, 0),
                       Vec3d(4, 0, 0)};
  EXPECT_EQ(waypointIndex(path, 0.01), std::optional<std::size_t>(1));  // never the first pose
  EXPECT_EQ(waypointIndex(path, 0.5), std::optional<std::size_t>(1));   // exactly there
  EXPECT_EQ(waypointIndex(path, 0.6), std::optional<std::size_t>(2));
  EXPECT_EQ(waypointIndex(path, 1.5), std::optional<std::size_t>(3));
  EXPECT_EQ(waypointIndex(path, 2.0), std::optional<std::size_t>(3));
  EXPECT_EQ(waypointIndex(path, 3.9), std::optional<std::size_t>(4));
  EXPECT_EQ(waypointIndex(path, 4.0), std::optional<std::size_t>(4));
  EXPECT_EQ(waypointIndex(path, 50.0), std::optional<std::size_t>(4));  // short path: the last
  // Along the path, not straight from the start: a U-turn back next to the start.
  const Path3d u = {Vec3d(0, 0, 0), Vec3d(1, 0, 0), Vec3d(1, 1, 0), Vec3d(0, 1, 0)};
  EXPECT_EQ(waypointIndex(u, 2.5), std::optional<std::size_t>(3));
}

TEST(Waypoint, NoneForAPathOfFewerThanTwoPoses) {
  EXPECT_FALSE(waypointIndex({}, 1.0).has_value());
  EXPECT_FALSE(waypointIndex({Vec3d(1, 2, 3)}, 1.0).has_value());
  EXPECT_EQ(waypointIndex({Vec3d(0, 0, 0), Vec3d(0.1, 0, 0)}, 1.0), std::optional<std::size_t>(1));
}

}  // namespace
}  // namespace me
