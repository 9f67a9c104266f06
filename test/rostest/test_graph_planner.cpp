// Talks to a running graph_planner_node (ground mode): publishes a corridor TSDF (full map), a
// traversability grid and the robot's TF; expects a path into the corridor, then, once the grid
// shows a barrier (T^g = 0 across the corridor), a deployment zone before it and exactly one
// HandoffGraph call carrying a well-formed unified graph. A foreign full map (another voxel size)
// on the way is refused and counted, and the real map's next update still applies.
#include "marsupial_explorer/common/navigation_graph.h"
#include "marsupial_explorer/ros/conversions.h"
#include "marsupial_explorer/tsdf/layer.h"
#include "marsupial_explorer/tsdf/tsdf_mirror.h"
#include "tsdf_corridors.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <marsupial_explorer/DeploymentZone.h>
#include <marsupial_explorer/HandoffGraph.h>
#include <marsupial_explorer/NavigationGraph.h>
#include <marsupial_explorer/TraversabilityGrid.h>
#include <marsupial_explorer/VoxelBlockArray.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <tf2_ros/transform_broadcaster.h>

#include <atomic>
#include <cmath>
#include <functional>
#include <map>
#include <mutex>

namespace me {
namespace {

namespace mmsg = ::marsupial_explorer;

// A corridor along +x, closed 1.7 m behind the start, observed within 7 m; the barrier is a 2 m
// patch of T^g = 0 across it, like a flight of stairs.
test::CorridorTsdfWorld world(bool barrier) {
  test::CorridorTsdfWorld w;
  w.corridors = {test::Rect{-1.7, 40.0, -1.7, 1.7}};
  if (barrier) w.barriers = {test::Rect{3.5, 5.5, -2.0, 2.0}};
  return w;
}

mmsg::TraversabilityGrid grid(bool barrier) { return toMsg(world(barrier).grid(8.0, 0.1)); }

bool waitFor(const std::function<bool()>& done, double timeout_s) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && ros::WallTime::now() < end) {
    if (done()) return true;
    ros::WallDuration(0.05).sleep();
  }
  return done();
}

TEST(GraphPlannerNode, PlansThenDeploysBeforeTheBarrierAndHandsOffOnce) {
  ros::NodeHandle nh;
  std::mutex mutex;
  std::string status;
  nav_msgs::Path path;
  std::size_t local_nodes = 0;
  std::optional<mmsg::DeploymentZone> zone;
  std::vector<mmsg::HandoffGraph::Request> handoffs;

  auto status_sub = nh.subscribe<std_msgs::String>("status", 5, [&](const auto& m) {
    std::lock_guard<std::mutex> lock(mutex);
    status = m->data;
  });
  auto path_sub = nh.subscribe<nav_msgs::Path>("planned_path", 5, [&](const auto& m) {
    std::lock_guard<std::mutex> lock(mutex);
    path = *m;
  });
  auto local_sub = nh.subscribe<mmsg::NavigationGraph>("local_graph", 5, [&](const auto& m) {
    std::lock_guard<std::mutex> lock(mutex);
    local_nodes = m->nodes.size();
  });
  auto zone_sub = nh.subscribe<mmsg::DeploymentZone>("deployment_zone", 5, [&](const auto& m) {
    std::lock_guard<std::mutex> lock(mutex);
    zone = *m;
  });
  boost::function<bool(mmsg::HandoffGraph::Request&, mmsg::HandoffGraph::Response&)> serve =
      [&](mmsg::HandoffGraph::Request& req, mmsg::HandoffGraph::Response& res) {
        std::lock_guard<std::mutex> lock(mutex);
        handoffs.push_back(req);
        res.accepted = true;
        res.frontiers_accepted = 1;
        return true;
      };
  auto handoff_srv = nh.advertiseService("/test_aerial/handoff_graph", serve);

  std::map<std::string, std::string> diagnostics;  // the planner's last values
  auto diagnostics_sub =
      nh.subscribe<diagnostic_msgs::DiagnosticArray>("/diagnostics", 5, [&](const auto& m) {
        std::lock_guard<std::mutex> lock(mutex);
        for (const auto& status : m->status) {
          if (status.name.find(": planner") == std::string::npos) continue;
          for (const auto& kv : status.values) diagnostics[kv.key] = kv.value;
        }
      });
  auto blocks_pub = nh.advertise<mmsg::VoxelBlockArray>("tsdf_blocks", 1, true);
  auto grid_pub = nh.advertise<mmsg::TraversabilityGrid>("traversability_grid", 1, true);
  Layer layer = world(false).layer();
  VoxelBlockArray blocks = extractBlocks(&layer, true, false);
  blocks.header.frame_id = "map";
  blocks_pub.publish(toMsg(blocks));
  std::atomic<bool> barrier{false};
  tf2_ros::TransformBroadcaster tf;
  auto timer = nh.createWallTimer(ros::WallDuration(0.1), [&](const ros::WallTimerEvent&) {
    geometry_msgs::TransformStamped t;
    t.header.stamp = ros::Time::now();
    t.header.frame_id = "map";
    t.child_frame_id = "base_link";
    t.transform.translation.z = 0.4;
    t.transform.rotation.w = 1.0;
    tf.sendTransform(t);
    static int n = 0;
    if (n++ % 5 == 0) grid_pub.publish(grid(barrier));
  });
  ros::AsyncSpinner spinner(2);
  spinner.start();

  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return status == "exploring" && path.poses.size() >= 2;
      },
      60.0))
      << "status '" << status << "'";
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_GT(local_nodes, 50u);
    EXPECT_EQ(path.header.frame_id, "map");
    EXPECT_GT(path.poses.back().pose.position.x, 2.0);  // it heads down the corridor
    EXPECT_FALSE(zone.has_value());
    EXPECT_TRUE(handoffs.empty());
  }

  // One foreign full map (0.4 m voxels) is refused, not adopted: a real update after it applies.
  auto foreign_pub = nh.advertise<mmsg::VoxelBlockArray>("tsdf_blocks", 5);
  ASSERT_TRUE(waitFor([&] { return foreign_pub.getNumSubscribers() > 0; }, 10.0));
  Layer foreign_layer(Layer::Config{0.4, 8});
  foreign_layer.allocateBlock(Vec3i(0, 0, 0));
  VoxelBlockArray foreign = extractBlocks(&foreign_layer, true, false);
  foreign.header.frame_id = "map";
  foreign_pub.publish(toMsg(foreign));
  ros::WallDuration(0.5).sleep();
  foreign_pub.publish(toMsg(blocks));  // the real source again
  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return diagnostics["geometry_changes_refused"] == "1" &&
               diagnostics["block_updates"] == "2";
      },
      10.0))
      << "geometry_changes_refused '" << diagnostics["geometry_changes_refused"]
      << "', block_updates '" << diagnostics["block_updates"] << "'";

  barrier = true;
  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return zone.has_value() && !handoffs.empty();
      },
      60.0))
      << "status '" << status << "'";
  ros::WallDuration(3.0).sleep();  // several more cycles: the same zone is not handed off again
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(status, "deployment");
  EXPECT_GT(zone->pose.position.x, 1.0);
  EXPECT_LT(zone->pose.position.x, 3.5 + 0.5);
  EXPECT_FALSE(zone->frontier_ids.empty());
  ASSERT_EQ(handoffs.size(), 1u);
  const NavigationGraph unified = fromMsg(handoffs[0].graph);
  EXPECT_EQ(unified.level, GraphLevel::kUnified);
  EXPECT_EQ(unified.header.frame_id, "map");
  const GraphSummary summary = summarizeGraph(unified);
  EXPECT_TRUE(summary.wellFormed()) << summary.describe(unified.level);
  EXPECT_GT(summary.frontiers, 0u);
  EXPECT_EQ(handoffs[0].deployment.id, zone->id);
  spinner.stop();
}

}  // namespace
}  // namespace me

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_graph_planner");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
