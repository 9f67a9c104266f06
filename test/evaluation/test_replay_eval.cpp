// replay_eval on bags: a tiny make_bag recording (ground robot only) and a synthesized mission bag
// (both robots' true poses, a deployment zone, the handoff log, TSDF blocks, the sim status), and
// its handling of bad input.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <marsupial_explorer/DeploymentZone.h>
#include <marsupial_explorer/HandoffLog.h>
#include <marsupial_explorer/VoxelBlockArray.h>
#include <rosbag/bag.h>
#include <std_msgs/String.h>
#include <yaml-cpp/yaml.h>

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string output;
};

Result runTool(const std::string& exe, const std::string& args) {
  Result r;
  FILE* p = popen((exe + " " + args + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[512];
  while (fgets(buf, sizeof buf, p)) r.output += buf;
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}
Result run(const std::string& args) { return runTool(ME_REPLAY_EVAL, args); }

struct ReplayEval : ::testing::Test {
  fs::path dir = fs::temp_directory_path() / ("me_replay_eval_" + std::to_string(::getpid()));
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }
};

TEST_F(ReplayEval, HelpAndBadInput) {
  Result r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("--bag"), std::string::npos);
  r = run("--world stairs_gallery --out " + dir.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--bag, --world and --out are required"), std::string::npos) << r.output;
  r = run("--bag /nonexistent.bag --world stairs_gallery --out " + dir.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("is not a file"), std::string::npos) << r.output;
  r = run("--bag x.bag --bogus 1");
  EXPECT_EQ(r.code, 2);
  const std::string junk = (dir / "junk.bag").string();
  std::ofstream(junk) << "this is not a bag";
  r = run("--bag " + junk + " --world stairs_gallery --out " + (dir / "r").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("cannot read bag"), std::string::npos) << r.output;
  r = run("--bag " + junk + " --world no_such_world --out " + (dir / "r").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("no_such_world"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "r"));
}

TEST_F(ReplayEval, MakeBagRefusesBadArgumentsWithExit2AndWritesNothing) {
  const std::string bag = (dir / "run.bag").string();
  Result r = runTool(ME_MAKE_BAG, "--world stairs_gallery --seed -1 --out " + bag);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--seed -1 must be >= 0"), std::string::npos) << r.output;
  r = runTool(ME_MAKE_BAG, "--world stairs_gallery --seed abc --out " + bag);
  EXPECT_EQ(r.code, 2) << r.output;
  r = runTool(ME_MAKE_BAG, "--world stairs_gallery --duration 0 --out " + bag);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("'duration'"), std::string::npos) << r.output;
  r = runTool(ME_MAKE_BAG, "--world stairs_gallery");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--world and --out are required"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(bag));
}

TEST_F(ReplayEval, MakeBagRecordingGivesGroundCoverage) {
  const std::string bag = (dir / "run.bag").string();
  ASSERT_EQ(std::system((std::string(ME_MAKE_BAG) +
                         " --world stairs_gallery --duration 2 --speed 2 "
                         "--out " +
                         bag + " >/dev/null 2>&1")
                            .c_str()),
            0);
  const Result r =
      run("--bag " + bag + " --world stairs_gallery --out " + (dir / "report").string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"report.md", "metrics.json", "coverage.png", "map.png"}) {
    EXPECT_TRUE(fs::exists(dir / "report" / f)) << f;
  }
  const YAML::Node j = YAML::LoadFile((dir / "report" / "metrics.json").string());
  EXPECT_GT(j["coverage"]["ground_m3"].as<double>(), 20.0);
  EXPECT_EQ(j["coverage"]["aerial_m3"].as<double>(), 0.0);
  EXPECT_FALSE(j["deployment"]["declared"].as<bool>());
  EXPECT_TRUE(j["deployment"]["distance_to_barrier_m"].IsNull());
  EXPECT_FALSE(j["ground"]["stuck"].as<bool>());
  EXPECT_NEAR(j["mission"]["duration_s"].as<double>(), 2.0, 0.6);
  EXPECT_NEAR(j["ground"]["distance_m"].as<double>(), 4.0, 1.0);
}

geometry_msgs::PoseStamped poseAt(double t, double x, double y, double z) {
  geometry_msgs::PoseStamped p;
  p.header.stamp = ros::Time(t);
  p.header.frame_id = "map";
  p.pose.position.x = x;
  p.pose.position.y = y;
  p.pose.position.z = z;
  p.pose.orientation.w = 1.0;
  return p;
}

diagnostic_msgs::KeyValue kv(const std::string& k, const std::string& v) {
  diagnostic_msgs::KeyValue x;
  x.key = k;
  x.value = v;
  return x;
}

TEST_F(ReplayEval, SynthesizedMissionGivesEveryFigure) {
  const std::string bag_path = (dir / "mission.bag").string();
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Write);
    const double t0 = 1000.0;
    // The Husky drives 2 -> 29.4 m in 27.4 s, the drone rides on it, then flies up the stairs and
    // along the gallery.
    for (int i = 0; i <= 60; ++i) {
      const double t = t0 + 0.5 * i;
      const double x = std::min(2.0 + 0.5 * i * 1.0, 29.4);
      bag.write("/ground_truth/pose", ros::Time(t), poseAt(t, x, 0.0, 0.0));
      const double xa = t - t0 < 28.0 ? x - 0.25 : std::min(29.4 + 1.5 * (t - t0 - 28.0), 48.0);
      const double za = t - t0 < 28.0 ? 0.55 : 4.2;
      bag.write("/ground_truth/aerial_pose", ros::Time(t), poseAt(t, xa, 0.0, za));
      diagnostic_msgs::DiagnosticArray status;
      status.header.stamp = ros::Time(t);
      diagnostic_msgs::DiagnosticStatus g;
      g.name = "mission_sim: ground";
      g.message = "driving";
      g.values = {kv("stuck", "false")};
      diagnostic_msgs::DiagnosticStatus a;
      a.name = "mission_sim: aerial";
      a.message = t - t0 < 28.0 ? "mounted" : "flying";
      a.values = {kv("flying", t - t0 < 28.0 ? "false" : "true")};
      diagnostic_msgs::DiagnosticStatus c;
      c.name = "mission_sim: clock";
      c.values = {kv("realtime_factor_overall", "1.25")};
      status.status = {g, a, c};
      bag.write("/mission_sim/status", ros::Time(t), status);
    }
    marsupial_explorer::VoxelBlockArray blocks;
    blocks.header.stamp = ros::Time(t0 + 20.0);
    blocks.header.frame_id = "map";
    blocks.full_map = true;
    for (int b = 0; b < 100; ++b) {
      marsupial_explorer::VoxelBlock blk;
      blk.index_x = b;
      blk.data.resize(16 * 16 * 16 * 16);
      blocks.blocks.push_back(blk);
    }
    bag.write("/ground/tsdf_blocks", ros::Time(t0 + 20.0), blocks);
    marsupial_explorer::DeploymentZone zone;
    zone.header.stamp = ros::Time(t0 + 27.5);
    zone.header.frame_id = "map";
    zone.id = 77;
    zone.pose.position.x = 29.4;
    zone.pose.orientation.w = 1.0;
    zone.reason = "step 0.20 m > h_crit";
    bag.write("/ground/deployment_zone", ros::Time(t0 + 27.5), zone);
    marsupial_explorer::HandoffLog log;  // the aerial side's record: no map size known there
    log.header.stamp = ros::Time(t0 + 27.8);
    log.header.frame_id = "map";
    log.side = "aerial";
    log.id = 77;
    log.outcome = marsupial_explorer::HandoffLog::ACCEPTED;
    log.reason = "accepted";
    log.payload_bytes = 5120;
    log.map_bytes = 0;
    bag.write("/aerial/handoff_log", ros::Time(t0 + 27.8), log);
    std_msgs::String wrong;  // a message of another type on a topic the evaluator reads
    wrong.data = "accepted";
    bag.write("/ground/handoff_log", ros::Time(t0 + 27.9), wrong);
  }
  const Result r = run("--bag " + bag_path + " --world stairs_gallery --voxel 0.5 --out " +
                       (dir / "report").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const YAML::Node j = YAML::LoadFile((dir / "report" / "metrics.json").string());
  EXPECT_TRUE(j["deployment"]["declared"].as<bool>());
  EXPECT_NEAR(j["deployment"]["time_s"].as<double>(), 27.5, 1e-6);
  EXPECT_LT(j["deployment"]["distance_to_barrier_m"].as<double>(), 0.4);
  EXPECT_EQ(j["handoff"]["payload_bytes"].as<double>(), 5120.0);
  EXPECT_EQ(j["handoff"]["map_bytes"].as<double>(), 100.0 * 65536.0);  // the blocks' voxel data
  EXPECT_NEAR(j["handoff"]["payload_to_map_ratio"].as<double>(), 5120.0 / 6553600.0, 1e-12);
  EXPECT_GT(j["coverage"]["ground_m3"].as<double>(), 50.0);
  EXPECT_GT(j["coverage"]["aerial_m3"].as<double>(), 20.0);
  EXPECT_GT(j["coverage"]["beyond_barrier_fraction"].as<double>(), 0.05);
  EXPECT_GT(j["coverage"]["deployment_region_fraction"].as<double>(),
            j["coverage"]["beyond_barrier_fraction"].as<double>());
  EXPECT_FALSE(j["ground"]["stuck"].as<bool>());
  EXPECT_DOUBLE_EQ(j["realtime_factor"].as<double>(), 1.25);
  bool noted = false;
  for (const auto& n : j["notes"]) {
    noted = noted || n.as<std::string>() ==
                         "/ground/handoff_log messages of type std_msgs/String were not read "
                         "(expected marsupial_explorer/HandoffLog)";
  }
  EXPECT_TRUE(noted) << "the wrong-type message is not noted";
  EXPECT_NE(r.output.find("deployment: at 27.5 s"), std::string::npos) << r.output;
}

}  // namespace
