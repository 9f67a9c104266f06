// Talks to a running mission_sim_node (stairs_gallery, rate 4) and graph_handoff_node: the clock
// and TF, a LiDAR cloud, the Husky driven into the stairs by a planned_path (stuck, with the
// reason, in the status), a command in an unknown frame dropped, and the drone launched by an
// accepted handoff, flying an aerial way point and never faster than its limit.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <marsupial_explorer/HandoffGraph.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace mmsg = ::marsupial_explorer;

struct Status {
  std::map<std::string, std::map<std::string, std::string>> values;  // status name -> key -> value
  std::map<std::string, std::string> messages;
  int count = 0;
  std::string get(const std::string& name, const std::string& key) const {
    const auto it = values.find("mission_sim: " + name);
    if (it == values.end()) return "";
    const auto kv = it->second.find(key);
    return kv == it->second.end() ? "" : kv->second;
  }
  double num(const std::string& name, const std::string& key) const {
    const std::string v = get(name, key);
    return v.empty() ? NAN : std::stod(v);
  }
};

class MissionSim : public ::testing::Test {
 protected:
  void SetUp() override {
    status_sub_ = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/mission_sim/status", 20, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
          for (const auto& s : m->status) {
            status_.messages[s.name] = s.message;
            for (const auto& kv : s.values) status_.values[s.name][kv.key] = kv.value;
          }
          ++status_.count;
        });
    path_pub_ = nh_.advertise<nav_msgs::Path>("/ground/planned_path", 1, true);
    aerial_wp_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("/aerial/way_point", 1, true);
  }
  bool waitFor(const std::function<bool()>& done, double wall_s) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(wall_s);
    ros::WallTime next_repeat = ros::WallTime::now();
    while (ros::ok() && ros::WallTime::now() < end) {
      ros::spinOnce();
      // Like the planner (2 Hz), commands are repeated: mission_sim stops the Husky otherwise.
      if (repeat_ && ros::WallTime::now() >= next_repeat) {
        repeat_();
        next_repeat = ros::WallTime::now() + ros::WallDuration(0.2);
      }
      if (done()) return true;
      ros::WallDuration(0.01).sleep();
    }
    return done();
  }
  static geometry_msgs::PoseStamped pose(const std::string& frame, double x, double y, double z) {
    geometry_msgs::PoseStamped p;
    p.header.frame_id = frame;
    p.pose.position.x = x;
    p.pose.position.y = y;
    p.pose.position.z = z;
    p.pose.orientation.w = 1.0;
    return p;
  }
  ros::NodeHandle nh_;
  ros::Subscriber status_sub_;
  ros::Publisher path_pub_, aerial_wp_pub_;
  Status status_;
  std::function<void()> repeat_;
};

TEST_F(MissionSim, ClockTfAndLidar) {
  ASSERT_TRUE(waitFor([] { return ros::Time::now().toSec() > 1000.0; }, 20.0));
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  ASSERT_TRUE(
      waitFor([&] { return buffer.canTransform("map", "ground/lidar", ros::Time(0)); }, 20));
  const auto T = buffer.lookupTransform("map", "ground/lidar", ros::Time(0));
  EXPECT_NEAR(T.transform.translation.z, 0.70, 0.05);  // LiDAR mast over the floor at z = 0
  EXPECT_TRUE(buffer.canTransform("aerial/odom", "aerial/lidar", ros::Time(0)));
  sensor_msgs::PointCloud2::ConstPtr cloud;
  auto sub = nh_.subscribe<sensor_msgs::PointCloud2>(
      "/ground/lidar/points", 1, [&](const sensor_msgs::PointCloud2::ConstPtr& m) { cloud = m; });
  ASSERT_TRUE(waitFor([&] { return cloud != nullptr; }, 30.0));
  EXPECT_EQ(cloud->header.frame_id, "ground/lidar");
  EXPECT_EQ(cloud->height, 64u);
  EXPECT_EQ(cloud->width, 1024u);
}

TEST_F(MissionSim, HuskyStopsAtTheStairsAndTheDroneFliesAfterTheHandoff) {
  ASSERT_TRUE(waitFor([&] { return status_.count > 0; }, 20.0));
  EXPECT_EQ(status_.get("aerial", "state"), "mounted");
  // A path in an unknown frame is dropped.
  nav_msgs::Path bad;
  bad.header.frame_id = "nowhere";
  bad.poses = {pose("nowhere", 5, 0, 0)};
  path_pub_.publish(bad);
  ASSERT_TRUE(waitFor([&] { return status_.get("ground", "commands_dropped") == "1"; }, 20.0));

  // The planner "chose wrong": straight up the stairs.
  nav_msgs::Path path;
  path.header.frame_id = "map";
  const std::vector<std::pair<double, double>> corners = {{2, 0}, {12, 0}, {33, 0}, {40, 0}};
  for (const auto& xy : corners) {
    path.poses.push_back(pose("map", xy.first, xy.second, 0.0));
  }
  repeat_ = [&] { path_pub_.publish(path); };
  ASSERT_TRUE(waitFor([&] { return status_.get("ground", "stuck") == "true"; }, 60.0))
      << "x = " << status_.get("ground", "x");
  EXPECT_GT(status_.num("ground", "x"), 28.5);
  EXPECT_LT(status_.num("ground", "x"), 30.0);
  EXPECT_NE(status_.get("ground", "stuck_reason").find("step up of 0.20 m"), std::string::npos)
      << status_.get("ground", "stuck_reason");
  EXPECT_NE(status_.messages["mission_sim: ground"].find("stuck: "), std::string::npos);
  EXPECT_EQ(status_.get("aerial", "state"), "mounted");  // no handoff yet
  EXPECT_EQ(status_.get("ground", "stuck_events"), "1");

  // The handoff: a valid unified graph to the real graph_handoff_node.
  ASSERT_TRUE(ros::service::waitForService("/aerial/handoff_graph", ros::Duration(20.0)));
  mmsg::HandoffGraph srv;
  srv.request.id = 42;
  srv.request.graph.header.frame_id = "map";
  srv.request.graph.level = mmsg::NavigationGraph::UNIFIED;
  for (int i = 0; i < 3; ++i) {
    mmsg::GraphNode n;
    n.id = 10 + i;
    n.position.x = 27.0 + i;
    n.position.z = 0.6;
    n.is_frontier = i == 2;
    srv.request.graph.nodes.push_back(n);
    if (i > 0) {
      mmsg::GraphEdge e;
      e.from_id = 9 + i;
      e.to_id = 10 + i;
      e.length_m = 1.0f;
      srv.request.graph.edges.push_back(e);
    }
  }
  srv.request.deployment.header.frame_id = "map";
  srv.request.deployment.id = 1;
  srv.request.deployment.pose.position.x = 28.5;
  srv.request.deployment.pose.orientation.w = 1.0;
  srv.request.deployment.frontier_ids = {12};
  ASSERT_TRUE(ros::service::call("/aerial/handoff_graph", srv));
  ASSERT_TRUE(srv.response.accepted) << srv.response.message;
  ASSERT_TRUE(waitFor([&] { return status_.get("aerial", "flying") == "true"; }, 20.0));
  EXPECT_NE(status_.get("aerial", "launch_reason").find("unified_graph"), std::string::npos);
  ASSERT_TRUE(waitFor([&] { return status_.get("aerial", "state") == "flying"; }, 30.0));

  // Over the stairs, in the drone's odometry frame (= map here).
  aerial_wp_pub_.publish(pose("aerial/odom", 32.0, 0.0, 3.0));
  ASSERT_TRUE(waitFor(
      [&] {
        return std::abs(status_.num("aerial", "x") - 32.0) < 0.3 &&
               std::abs(status_.num("aerial", "z") - 3.0) < 0.3;
      },
      60.0))
      << "at " << status_.get("aerial", "x") << ", " << status_.get("aerial", "z");
  EXPECT_LE(status_.num("aerial", "max_speed_mps"), 1.0 + 1e-6);
  EXPECT_GE(status_.num("aerial", "min_clearance_m"), 0.35);
  EXPECT_GT(status_.num("aerial", "endurance_left_s"), 0.0);
  // The Husky is still stuck where the stairs stopped it, however often the path came again.
  EXPECT_EQ(status_.get("ground", "stuck"), "true");
  EXPECT_EQ(status_.get("ground", "stuck_events"), "1");
  EXPECT_GT(std::stoi(status_.get("ground", "commands")), 10);
  // The 60 s endurance runs out: it lands.
  ASSERT_TRUE(waitFor([&] { return status_.get("aerial", "state") == "landed"; }, 60.0));
  EXPECT_EQ(status_.num("aerial", "endurance_left_s"), 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_mission_sim");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
