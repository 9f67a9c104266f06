// mission_evaluator_node over ROS: true poses, a deployment zone at the stairs' foot, a HandoffLog
// and the sim status published in sim time; ~write_report writes the report and ~summary states it.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <marsupial_explorer/DeploymentZone.h>
#include <marsupial_explorer/HandoffLog.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>
#include <yaml-cpp/yaml.h>

#include <gtest/gtest.h>

#include <filesystem>

namespace {

geometry_msgs::PoseStamped poseAt(const ros::Time& t, double x, double z) {
  geometry_msgs::PoseStamped p;
  p.header.stamp = t;
  p.header.frame_id = "map";
  p.pose.position.x = x;
  p.pose.position.z = z;
  p.pose.orientation.w = 1.0;
  return p;
}

TEST(MissionEvaluatorNode, ReportsWhatItWasShown) {
  ros::NodeHandle nh;
  auto clock = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  auto ground = nh.advertise<geometry_msgs::PoseStamped>("/ground_truth/pose", 10);
  auto aerial = nh.advertise<geometry_msgs::PoseStamped>("/ground_truth/aerial_pose", 10);
  auto zone = nh.advertise<marsupial_explorer::DeploymentZone>("/ground/deployment_zone", 1, true);
  auto log = nh.advertise<marsupial_explorer::HandoffLog>("/ground/handoff_log", 1, true);
  std::string summary;
  auto sub = nh.subscribe<std_msgs::String>(
      "/mission_evaluator/summary", 1,
      [&](const std_msgs::String::ConstPtr& m) { summary = m->data; });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (zone.getNumSubscribers() == 0 || ground.getNumSubscribers() == 0 ||
         clock.getNumSubscribers() == 0) {
    ASSERT_LT(ros::WallTime::now(), deadline) << "the evaluator did not subscribe";
    ros::WallDuration(0.1).sleep();
  }
  for (int i = 0; i <= 300; ++i) {
    const ros::Time t(1000.0 + 0.1 * i);
    rosgraph_msgs::Clock c;
    c.clock = t;
    clock.publish(c);
    const double x = std::min(2.0 + 0.1 * i, 29.4);
    ground.publish(poseAt(t, x, 0.0));
    aerial.publish(poseAt(t, i < 280 ? x - 0.25 : 31.0 + 0.1 * (i - 280), i < 280 ? 0.55 : 4.2));
    if (i == 275) {
      marsupial_explorer::DeploymentZone z;
      z.header.stamp = t;
      z.header.frame_id = "map";
      z.id = 5;
      z.pose.position.x = 29.4;
      z.pose.orientation.w = 1.0;
      zone.publish(z);
      marsupial_explorer::HandoffLog l;
      l.header.stamp = t;
      l.side = "ground";
      l.id = 5;
      l.outcome = marsupial_explorer::HandoffLog::ACCEPTED;
      l.payload_bytes = 4000;
      l.map_bytes = 800000;
      log.publish(l);
    }
    ros::WallDuration(0.01).sleep();
  }
  ros::WallDuration(0.5).sleep();
  std_srvs::Trigger srv;
  ASSERT_TRUE(ros::service::waitForService("/mission_evaluator/write_report", ros::Duration(10.0)));
  ASSERT_TRUE(ros::service::call("/mission_evaluator/write_report", srv));
  EXPECT_TRUE(srv.response.success) << srv.response.message;
  const ros::WallTime wait = ros::WallTime::now() + ros::WallDuration(10.0);
  while (summary.empty() && ros::WallTime::now() < wait) ros::WallDuration(0.1).sleep();
  ASSERT_FALSE(summary.empty());
  const YAML::Node j = YAML::Load(summary);
  EXPECT_TRUE(j["deployment"]["declared"].as<bool>());
  EXPECT_NEAR(j["deployment"]["time_s"].as<double>(), 27.5, 0.15);
  EXPECT_LT(j["deployment"]["distance_to_barrier_m"].as<double>(), 0.4);
  EXPECT_EQ(j["handoff"]["payload_bytes"].as<double>(), 4000.0);
  EXPECT_EQ(j["handoff"]["map_bytes"].as<double>(), 800000.0);
  EXPECT_GT(j["coverage"]["ground_m3"].as<double>(), 50.0);
  EXPECT_GT(j["coverage"]["aerial_m3"].as<double>(), 0.0);  // it flew (> 1 m from the Husky)
  EXPECT_FALSE(j["ground"]["stuck"].as<bool>());
  EXPECT_TRUE(j["nodes"].IsSequence());
  for (const char* f : {"report.md", "metrics.json", "coverage.png", "map.png"}) {
    EXPECT_TRUE(
        std::filesystem::exists(std::string("/tmp/me_mission_evaluator_rostest/report/") + f))
        << f;
  }
  std::filesystem::remove_all("/tmp/me_mission_evaluator_rostest");
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_mission_evaluator");
  return RUN_ALL_TESTS();
}
