// Talks to a running elevation_mapping_node: replays the real luminar_highway_lidar.bag, checks
// the road ahead, the OccupancyGrid and cloud outputs, diagnostics (a cloud without TF is
// dropped and counted), and the query_footprint / save_map / clear_map / load_map services.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <marsupial_explorer/LoadMap.h>
#include <marsupial_explorer/QueryFootprint.h>
#include <marsupial_explorer/SaveMap.h>
#include <marsupial_explorer/TraversabilityGrid.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <cmath>
#include <fstream>
#include <map>

namespace {

namespace mmsg = ::marsupial_explorer;

template <typename Pred>
bool spinUntil(Pred pred, double timeout_s) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && !pred() && ros::WallTime::now() < deadline) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  return pred();
}

std::map<std::string, double> diagnosticValues(const diagnostic_msgs::DiagnosticArray& a) {
  std::map<std::string, double> v;
  for (const auto& s : a.status) {
    if (s.name.find("elevation map") == std::string::npos) continue;
    for (const auto& kv : s.values) v[kv.key] = std::stod(kv.value);
  }
  return v;
}

struct RoadStats {
  std::size_t road = 0, known = 0, good = 0;
};

// Road cells: within 20 m of the sensor, ahead of it (+y, its viewing direction), on the road
// surface between its edges (-6 m < x < 4 m in the recording; beyond lie a curb that rises as a
// 10-12 degree slope at x = 4-5 m, then vehicles, a barrier and vegetation), with a height near
// the road level (|z| < 0.3 m in odom, the sensor being 3.1 m above the road).
RoadStats roadStats(const mmsg::TraversabilityGrid& g) {
  RoadStats s;
  for (std::uint32_t iy = 0; iy < g.size_y; ++iy) {
    for (std::uint32_t ix = 0; ix < g.size_x; ++ix) {
      const double x = g.origin.x + (ix + 0.5) * g.resolution_m;
      const double y = g.origin.y + (iy + 0.5) * g.resolution_m;
      const std::size_t i = iy * g.size_x + ix;
      if (y <= 0.0 || std::hypot(x, y) > 20.0 || x <= -6.0 || x >= 4.0) continue;
      if (std::isnan(g.elevation[i]) || std::abs(g.elevation[i]) > 0.3) continue;
      ++s.road;
      if (std::isnan(g.traversability[i])) continue;
      ++s.known;
      s.good += g.traversability[i] >= 0.8f;
    }
  }
  return s;
}

geometry_msgs::TransformStamped staticTransform(const std::string& parent, const std::string& child,
                                                double z) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = ros::Time(0);
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.z = z;
  t.transform.rotation.w = 1.0;
  return t;
}

TEST(ElevationMappingNode, ReplaysTheLuminarBagAndServesTheMap) {
  ros::NodeHandle nh;
  tf2_ros::StaticTransformBroadcaster tf_static;
  tf_static.sendTransform({staticTransform("odom", "base_link", 0.0),
                           staticTransform("base_link", "luminar_lidar", 3.1)});
  mmsg::TraversabilityGrid::ConstPtr grid;
  nav_msgs::OccupancyGrid::ConstPtr occupancy;
  sensor_msgs::PointCloud2::ConstPtr elevation_cloud;
  std::map<std::string, double> diag;
  auto grid_sub = nh.subscribe<mmsg::TraversabilityGrid>(
      "traversability_grid", 1, [&](const mmsg::TraversabilityGrid::ConstPtr& m) { grid = m; });
  auto occ_sub = nh.subscribe<nav_msgs::OccupancyGrid>(
      "traversability_map", 1, [&](const nav_msgs::OccupancyGrid::ConstPtr& m) { occupancy = m; });
  auto cloud_sub = nh.subscribe<sensor_msgs::PointCloud2>(
      "elevation_cloud", 1,
      [&](const sensor_msgs::PointCloud2::ConstPtr& m) { elevation_cloud = m; });
  auto diag_sub = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
        const auto v = diagnosticValues(*m);
        if (!v.empty()) diag = v;
      });
  auto pub = nh.advertise<sensor_msgs::PointCloud2>("lidar/points", 10);
  ASSERT_TRUE(ros::service::waitForService("query_footprint", ros::Duration(30.0)));
  ASSERT_TRUE(spinUntil([&] { return pub.getNumSubscribers() > 0; }, 20.0));

  rosbag::Bag bag(std::string(ME_SHARED_DATA_DIR) + "/luminar_highway_lidar.bag");
  rosbag::View view(bag, rosbag::TopicQuery("/luminar_pointcloud"));
  std::size_t sent = 0;
  for (const rosbag::MessageInstance& m : view) {
    const auto cloud = m.instantiate<sensor_msgs::PointCloud2>();
    ASSERT_TRUE(cloud);
    pub.publish(cloud);
    ++sent;
    spinUntil([] { return false; }, 0.2);
  }
  ASSERT_EQ(sent, 5u);
  sensor_msgs::PointCloud2 orphan = *view.begin()->instantiate<sensor_msgs::PointCloud2>();
  orphan.header.frame_id = "frame_without_tf";
  pub.publish(orphan);

  ASSERT_TRUE(spinUntil(
      [&] { return diag.count("clouds_dropped_tf") && diag["clouds_dropped_tf"] >= 1.0; }, 20.0))
      << "a cloud without TF must be dropped and counted";
  EXPECT_EQ(diag["clouds_integrated"], 5.0);
  EXPECT_GT(diag["points_fused"], 1000.0);
  EXPECT_GT(diag["points_dropped_range"], 0.0);  // the bag reaches 250 m
  EXPECT_GT(diag["points_dropped_band"], 0.0);   // trees, signs, bridges
  EXPECT_LT(diag["update_time_max_ms"], 200.0);
  // Publications follow every change within 1 / publish_rate_hz (0.2 s).
  spinUntil([] { return false; }, 0.6);
  ASSERT_TRUE(spinUntil([&] { return grid && occupancy && elevation_cloud; }, 10.0));
  ASSERT_EQ(grid->header.frame_id, "odom");
  ASSERT_EQ(grid->size_x, 160u);  // 40 m at 0.25 m
  ASSERT_EQ(grid->traversability.size(), 160u * 160u);

  const RoadStats road = roadStats(*grid);
  ROS_INFO("road cells %zu, known %zu, T^g >= 0.8 on %zu", road.road, road.known, road.good);
  EXPECT_GE(road.road, 100u);  // > 6 m^2 at 0.25 m: the sparse scan lines between 8 and 20 m
  EXPECT_GE(double(road.known) / road.road, 0.9);  // the road is known...
  EXPECT_GE(double(road.good) / road.known, 0.9);  // ...and T^g >= 0.8 on >= 90 % of it

  EXPECT_EQ(occupancy->info.width, grid->size_x);
  EXPECT_EQ(occupancy->data.size(), grid->traversability.size());
  for (std::size_t i = 0; i < occupancy->data.size(); ++i) {
    const float t = grid->traversability[i];
    if (std::isnan(t)) {
      ASSERT_EQ(occupancy->data[i], -1);
    } else {
      ASSERT_EQ(occupancy->data[i], std::lround(100.0 * (1.0 - t)));
    }
  }
  EXPECT_GT(elevation_cloud->width, road.road);

  // A footprint on the road ahead.
  mmsg::QueryFootprint q;
  q.request.x = 2.0;
  q.request.y = 13.5;
  q.request.yaw = 0.3;
  q.request.length_m = 3.0;
  q.request.width_m = 2.0;
  ASSERT_TRUE(ros::service::call("query_footprint", q));
  const double cells = 3.0 * 2.0 / (grid->resolution_m * grid->resolution_m);
  EXPECT_NEAR(q.response.cell_count, cells, 0.1 * cells);  // centres inside 3 m x 2 m
  EXPECT_LT(q.response.unknown_fraction, 1.0f);

  // save → clear → load: the query answers the same again; a corrupt file is refused.
  const std::string path = "/tmp/test_elevation_mapping_" + std::to_string(::getpid()) + ".mem";
  mmsg::SaveMap save;
  save.request.path = path;
  ASSERT_TRUE(ros::service::call("save_map", save));
  ASSERT_TRUE(save.response.success) << save.response.message;
  std_srvs::Trigger clear;
  ASSERT_TRUE(ros::service::call("clear_map", clear));
  EXPECT_TRUE(clear.response.success);
  mmsg::QueryFootprint cleared = q;
  ASSERT_TRUE(ros::service::call("query_footprint", cleared));
  EXPECT_EQ(cleared.response.unknown_fraction, 1.0f);
  mmsg::LoadMap load;
  load.request.path = path;
  ASSERT_TRUE(ros::service::call("load_map", load));
  ASSERT_TRUE(load.response.success) << load.response.message;
  mmsg::QueryFootprint again = q;
  ASSERT_TRUE(ros::service::call("query_footprint", again));
  EXPECT_EQ(again.response.cell_count, q.response.cell_count);
  EXPECT_FLOAT_EQ(again.response.unknown_fraction, q.response.unknown_fraction);
  EXPECT_FLOAT_EQ(again.response.trav_avg, q.response.trav_avg);

  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    f.put('\x7f');
  }
  mmsg::LoadMap corrupt;
  corrupt.request.path = path;
  ASSERT_TRUE(ros::service::call("load_map", corrupt));
  EXPECT_FALSE(corrupt.response.success);
  EXPECT_NE(corrupt.response.message.find("unchanged"), std::string::npos);
  // A device (it would read forever) and a directory: refused at once, the service answers.
  for (const std::string& not_a_file : {std::string("/dev/zero"), std::string("/tmp")}) {
    const ros::WallTime t0 = ros::WallTime::now();
    mmsg::LoadMap refused;
    refused.request.path = not_a_file;
    ASSERT_TRUE(ros::service::call("load_map", refused)) << not_a_file;
    EXPECT_FALSE(refused.response.success);
    EXPECT_NE(refused.response.message.find("not a regular file"), std::string::npos)
        << refused.response.message;
    EXPECT_LT((ros::WallTime::now() - t0).toSec(), 2.0) << not_a_file;
  }
  mmsg::SaveMap to_directory;
  to_directory.request.path = "/tmp";
  ASSERT_TRUE(ros::service::call("save_map", to_directory));
  EXPECT_FALSE(to_directory.response.success);
  EXPECT_NE(to_directory.response.message.find("is a directory"), std::string::npos);
  mmsg::QueryFootprint after = q;
  ASSERT_TRUE(ros::service::call("query_footprint", after));
  EXPECT_FLOAT_EQ(after.response.trav_avg, q.response.trav_avg);
  std::remove(path.c_str());

  // The node with w_s = 0.9 (weights sum to 1.6) stopped before advertising anything.
  EXPECT_FALSE(ros::service::exists("/bad/query_footprint", false));
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_elevation_mapping");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
