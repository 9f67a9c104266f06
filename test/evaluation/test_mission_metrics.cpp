// MissionMetrics against stairs_gallery's ground truth: the distance from a zone to the true
// barrier, stuck detection, the handoff bytes, and metrics.json read back with the required keys.
#include "eval_worlds.h"

#include "marsupial_explorer/evaluation/mission_metrics.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

namespace me {
namespace {

TEST(MissionMetrics, ZoneAtTheStairsFootIsAtTheBarrier) {
  const auto& sg = test::StairsGallery::get();
  ASSERT_FALSE(sg.reach.deployment_boundary_W.empty());
  const MissionMetrics m(sg.reach, *sg.grid, MissionMetrics::Config());
  // Rubble tops and hall corners are not part of the barrier: fewer points than the boundary.
  ASSERT_FALSE(m.barrier().empty());
  EXPECT_LT(m.barrier().size(), sg.reach.deployment_boundary_W.size());
  // The last drivable floor before the first riser (stairs start at x = 30 m; the Husky's
  // footprint disc, 0.385 m, keeps its centre about 0.4–0.5 m short of it).
  Vec3d nearest;
  const double at_foot = m.distanceToBarrier(Vec3d(29.5, 0.0, 0.0), &nearest);
  EXPECT_LT(at_foot, 0.35) << "nearest boundary point " << nearest.transpose();
  EXPECT_GT(nearest.x(), 28.8);
  EXPECT_LT(nearest.x(), 30.0);
  // The checkpoint "stair_foot" is 1 m further back.
  const double at_checkpoint = m.distanceToBarrier(Vec3d(28.5, 0.0, 0.0));
  EXPECT_GT(at_checkpoint, 0.4);
  EXPECT_LT(at_checkpoint, 1.1);
  EXPECT_GT(at_checkpoint, at_foot);
  // At the start, the nearest barrier is the pit's rim (pit opening y in [8.75, 11.25] at x = 12).
  const double at_start = m.distanceToBarrier(Vec3d(2.0, 0.0, 0.0), &nearest);
  EXPECT_GT(at_start, 10.0);
  EXPECT_NEAR(nearest.x(), 12.0, 2.0);
  EXPECT_NEAR(nearest.y(), 8.0, 1.0);
  // A zone on the gallery (z = 3) is not compared with the tunnel floor under it.
  const double on_gallery = m.distanceToBarrier(Vec3d(26.0, 0.0, 3.0));
  EXPECT_GT(on_gallery, 2.0);
}

// A dead end under a shaft (world_gen --seed 1100 --family shaft, a tuning seed): the region beyond
// (the upper shaft and the loft) lies metres above the boundary on the floor under the shaft, so
// the boundary counts through the shortest way into it, as world_gen's analysis counts it.
struct Shaft1100 : ::testing::Test {
  const World world =
      World::fromYamlFile(std::string(ME_SOURCE_DIR) + "/test/data/worlds/gen_shaft_1100.yaml");
  const ReachabilityMap reach =
      Reachability(RobotModel::husky().reachabilityConfig()).compute(world, world.info().start_W);
  const FreeSpaceGrid grid{world, reach, FreeSpaceGrid::Config()};
};

TEST_F(Shaft1100, AShaftsBoundaryOnTheFloorIsItsBarrier) {
  EXPECT_GT(grid.beyondVolumeM3(), 50.0);
  const MissionMetrics m(reach, grid, MissionMetrics::Config());
  ASSERT_FALSE(m.barrier().empty());
  Vec3d nearest;
  // The shaft's axis is at (19.35, 1.03); the planner's zone in test_planner_sim is near (18.5,
  // 0.3).
  EXPECT_LT(m.distanceToBarrier(Vec3d(18.5, 0.3, 0.0), &nearest), 2.0) << nearest.transpose();
  EXPECT_LT((nearest.head<2>() - Vec2d(19.353, 1.031)).norm(), 3.0) << nearest.transpose();
  EXPECT_GT(m.distanceToBarrier(Vec3d(2.0, -1.4, 0.0)), 10.0);  // the start area
}

// The same shaft: a zone on the floor under it lies metres below the loft, the only region
// beyond, so no beyond voxel is within region_search_m; the region is the one whose way in
// starts there, and the drone's share of it is reported (held-out 2100-2103 read n/a).
TEST_F(Shaft1100, AZoneUnderAShaftIsTheLoftsWayIn) {
  ASSERT_GE(grid.regionCount(), 1u);
  const Vec3d zone(18.5, 0.3, 0.0);
  EXPECT_GE(grid.regionEnteredNear(zone, 3.0), 0);
  EXPECT_EQ(grid.regionEnteredNear(Vec3d(2.0, -1.4, 0.0), 3.0), -1);  // the start area
  CoverageTracker cov(world, grid, CoverageTracker::Config());
  MissionMetrics m(reach, grid, MissionMetrics::Config());
  m.observeTime(100.0);
  m.addDeployment({110.0, 1, zone, 0.3, "overhead opening"});
  Transform T = Transform::Identity();
  T.translation() = Vec3d(19.35, 1.03, 1.2);  // the drone under the shaft, then up it
  for (int i = 0; i < 12; ++i) {
    T.translation().z() = 1.2 + 0.6 * i;
    cov.update(EvalRobot::kAerial, 111.0 + i, T);
    m.observeTime(111.0 + i);
  }
  const MissionSummary s = m.summarize(cov);
  EXPECT_EQ(s.deployment_region, grid.regionEnteredNear(zone, 3.0));
  EXPECT_GT(s.deployment_region_m3, 50.0);
  EXPECT_GT(s.deployment_region_fraction, 0.0);
  EXPECT_LE(s.deployment_region_fraction, 1.0);
}

TEST(MissionMetrics, NoBoundaryGivesNoDistance) {
  const World world = test::hallWithPillar();
  const ReachabilityMap reach =
      Reachability(RobotModel::husky().reachabilityConfig()).compute(world, world.info().start_W);
  const FreeSpaceGrid grid(world, reach, FreeSpaceGrid::Config());
  const MissionMetrics m(reach, grid, MissionMetrics::Config());
  EXPECT_TRUE(m.barrier().empty());
  EXPECT_TRUE(std::isnan(m.distanceToBarrier(Vec3d(2.0, 0.0, 0.0))));
}

TEST(MissionMetrics, StuckIsReadFromTheSimStatus) {
  EXPECT_TRUE(MissionMetrics::statusSaysStuck("ground: STUCK at (29.6, 0.1): step 0.2 m"));
  EXPECT_TRUE(MissionMetrics::statusSaysStuck("{\"ground_stuck\": true}"));
  EXPECT_FALSE(
      MissionMetrics::statusSaysStuck("{\"ground_stuck\": false, \"aerial\": \"flying\"}"));
  EXPECT_FALSE(MissionMetrics::statusSaysStuck("stuck=0 t=12.0"));
  EXPECT_FALSE(MissionMetrics::statusSaysStuck("ground: driving; aerial: docked"));
}

struct Recorded : ::testing::Test {
  const test::StairsGallery& sg = test::StairsGallery::get();
  const FreeSpaceGrid& grid = *sg.grid;
  CoverageTracker cov{sg.world, grid, CoverageTracker::Config()};
  MissionMetrics m{sg.reach, grid, MissionMetrics::Config()};

  static Transform at(double x, double y, double z) {
    Transform T = Transform::Identity();
    T.translation() = Vec3d(x, y, z);
    return T;
  }

  void SetUp() override {
    m.setWorldName("stairs_gallery");
    for (int i = 0; i <= 20; ++i) {
      cov.update(EvalRobot::kGround, 100.0 + i, at(2.0 + 1.3 * i, 0.0, 0.0));
      m.observeTime(100.0 + i);
    }
    m.addDeployment({115.0, 7, Vec3d(29.4, 0.1, 0.0), 0.29, "step 0.2 m > h_crit"});
    m.addDeployment({116.0, 7, Vec3d(20.0, 0.0, 0.0), 0.29, "repeat"});  // same id: ignored
    HandoffRecord refused{117.0, 42, "refused", 1500, kNoValue, "not co-localized"};
    HandoffRecord accepted{118.0, 42, "accepted", 2048, kNoValue, "ok"};
    m.addHandoff(refused);
    m.addHandoff(accepted);
    m.setMapBytes(1024000, "tsdf_blocks");
    for (int i = 0; i < 10; ++i) {
      cov.update(EvalRobot::kAerial, 121.0 + i, at(30.0 + 2.0 * i, 0.0, 4.0));
      m.observeTime(121.0 + i);
    }
    m.addSimStatus(119.0, "ground: stopped at the zone");
    m.setNodeCpu({{"/ground/graph_planner_node", 12.5, 30.0, 31.0}});
    m.setRealtimeFactor(1.7);
  }
};

TEST_F(Recorded, SummaryStatesTheMission) {
  const MissionSummary s = m.summarize(cov);
  EXPECT_TRUE(s.deployed);
  EXPECT_EQ(s.zones, 1u);
  EXPECT_DOUBLE_EQ(s.deployment_time_s, 15.0);
  EXPECT_LT(s.distance_to_barrier_m, 0.4);
  EXPECT_TRUE(s.handoff_accepted);
  EXPECT_DOUBLE_EQ(s.payload_bytes, 2048.0);
  EXPECT_DOUBLE_EQ(s.map_bytes, 1024000.0);
  EXPECT_DOUBLE_EQ(s.payload_to_map_ratio, 0.002);
  EXPECT_EQ(s.map_source, "tsdf_blocks");
  EXPECT_FALSE(s.ground_stuck);
  EXPECT_GT(s.ground_m3, 50.0);
  EXPECT_GT(s.aerial_m3, 20.0);
  EXPECT_GT(s.combined_to_ground_ratio, 1.0);
  EXPECT_GT(s.beyond_barrier_fraction, 0.0);
  EXPECT_LT(s.beyond_barrier_fraction, 1.0);
  EXPECT_GE(s.deployment_region, 0);
  EXPECT_GE(s.deployment_region_fraction, s.beyond_barrier_fraction);
  EXPECT_NEAR(s.ground_distance_m, 26.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.duration_s, 30.0);
  m.addSimStatus(125.0, "ground: stuck at (29.6, 0.0)");
  EXPECT_TRUE(m.summarize(cov).ground_stuck);
  EXPECT_TRUE(m.summarize(cov).fall_events.empty());
}

// A drive over a drop is a fall, counted apart from stuck events, in metrics.json and the report.
TEST_F(Recorded, AFallIsItsOwnEvent) {
  m.addSimStatus(122.0, "ground: fall: drove over a drop of 2.00 m at (12.0, 8.8)", 0, true);
  m.addSimStatus(122.5, "ground: fall: drove over a drop of 2.00 m at (12.0, 8.8)", 0, true);
  const MissionSummary s = m.summarize(cov);
  ASSERT_EQ(s.fall_events.size(), 1u);  // the same status twice is one event
  EXPECT_FALSE(s.ground_stuck);
  const YAML::Node j = YAML::Load(metricsJson(s));
  EXPECT_EQ(j["ground"]["falls"].as<int>(), 1);
  EXPECT_NE(j["ground"]["fall_events"][0]["status"].as<std::string>().find("drop of 2.00 m"),
            std::string::npos);
}

TEST_F(Recorded, MetricsJsonRoundTripsWithTheRequiredKeys) {
  const MissionSummary s = m.summarize(cov);
  const std::string text = metricsJson(s);
  const YAML::Node j = YAML::Load(text);  // JSON is YAML
  ASSERT_TRUE(j.IsMap()) << text;
  const char* required[][2] = {{"deployment", "distance_to_barrier_m"},
                               {"deployment", "time_s"},
                               {"handoff", "payload_bytes"},
                               {"handoff", "map_bytes"},
                               {"handoff", "payload_to_map_ratio"},
                               {"coverage", "ground_m3"},
                               {"coverage", "aerial_m3"},
                               {"coverage", "beyond_barrier_fraction"},
                               {"ground", "stuck"}};
  for (const auto& k : required) {
    ASSERT_TRUE(j[k[0]] && j[k[0]][k[1]]) << k[0] << "." << k[1] << " missing in\n" << text;
  }
  ASSERT_TRUE(j["realtime_factor"]);
  EXPECT_NEAR(j["deployment"]["distance_to_barrier_m"].as<double>(), s.distance_to_barrier_m, 1e-6);
  EXPECT_DOUBLE_EQ(j["deployment"]["time_s"].as<double>(), 15.0);
  EXPECT_EQ(j["handoff"]["payload_bytes"].as<double>(), 2048.0);
  EXPECT_EQ(j["handoff"]["map_bytes"].as<double>(), 1024000.0);
  EXPECT_NEAR(j["handoff"]["payload_to_map_ratio"].as<double>(), 0.002, 1e-12);
  EXPECT_NEAR(j["coverage"]["ground_m3"].as<double>(), s.ground_m3, 1e-6);
  EXPECT_NEAR(j["coverage"]["aerial_m3"].as<double>(), s.aerial_m3, 1e-6);
  EXPECT_NEAR(j["coverage"]["beyond_barrier_fraction"].as<double>(), s.beyond_barrier_fraction,
              1e-8);
  EXPECT_FALSE(j["ground"]["stuck"].as<bool>());
  EXPECT_DOUBLE_EQ(j["realtime_factor"].as<double>(), 1.7);
  EXPECT_EQ(j["deployment"]["id"].as<std::uint64_t>(), 7u);
  EXPECT_EQ(j["nodes"][0]["name"].as<std::string>(), "/ground/graph_planner_node");
}

TEST(MetricsJson, MissingValuesAreNull) {
  MissionSummary s;  // nothing measured
  const std::string text = metricsJson(s);
  const YAML::Node j = YAML::Load(text);
  EXPECT_TRUE(j["deployment"]["distance_to_barrier_m"].IsNull()) << text;
  EXPECT_TRUE(j["realtime_factor"].IsNull());
  EXPECT_FALSE(j["deployment"]["declared"].as<bool>());
  EXPECT_EQ(text.find("nan"), std::string::npos);
}

TEST(MetricsJson, StringsAreEscapedAndIntegersExact) {
  MissionSummary s;
  s.world = "a \"quoted\"\nworld";
  s.deployed = true;
  s.deployment.id = 18446744073709551615ull;
  s.notes = {"first", "second \\ note"};
  const std::string text = metricsJson(s);
  const YAML::Node j = YAML::Load(text);
  EXPECT_EQ(j["world"].as<std::string>(), s.world) << text;
  EXPECT_EQ(j["deployment"]["id"].as<std::uint64_t>(), 18446744073709551615ull);
  ASSERT_EQ(j["notes"].size(), 2u);
  EXPECT_EQ(j["notes"][1].as<std::string>(), "second \\ note");
  // The keys in the order written: world, mission, deployment, ...
  EXPECT_LT(text.find("\"world\""), text.find("\"mission\""));
  EXPECT_LT(text.find("\"mission\""), text.find("\"deployment\""));
}

}  // namespace
}  // namespace me
