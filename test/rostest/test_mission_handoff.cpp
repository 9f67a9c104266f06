// The mission over two namespaces, as on two robots' computers: a stairs_gallery bag written by
// the sim library is replayed on simulated time into /ground (ground.launch); the drone rides on
// the Husky (aerial.launch): its LiDAR is the same scan, re-published in aerial/lidar, and its
// odometry frame aerial/odom is a known transform away from map. The test co-localizes the two
// robots, waits for the ground planner's deployment zone and handoff, then "flies" the drone to
// the zone and expects the aerial planner to report frontiers beyond the barrier.
#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/ros/conversions.h"
#include "marsupial_explorer/ros/sim_bag_writer.h"

#include <gtest/gtest.h>
#include <marsupial_explorer/Colocalize.h>
#include <marsupial_explorer/DeploymentZone.h>
#include <marsupial_explorer/HandoffLog.h>
#include <marsupial_explorer/NavigationGraph.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_msgs/String.h>
#include <tf2/buffer_core.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <optional>

namespace {

namespace mmsg = ::marsupial_explorer;
using me::Transform;

// aerial/odom in map: the drone's odometry started elsewhere (any yaw, metres away).
const Transform kT_map_aodom = me::makeTransformXyzYaw(1.5, -2.0, 0.4, 2.2);

struct Observed {
  std::mutex mutex;
  std::vector<mmsg::HandoffLog> ground_logs, aerial_logs;
  std::optional<mmsg::DeploymentZone> ground_zone, aerial_zone;
  std::optional<mmsg::NavigationGraph> aerial_unified, aerial_local;
  std::string ground_status, aerial_status;
};

geometry_msgs::TransformStamped stamped(const Transform& T, const std::string& parent,
                                        const std::string& child, const ros::Time& stamp) {
  geometry_msgs::TransformStamped t = tf2::eigenToTransform(T);
  t.header.frame_id = parent;
  t.header.stamp = stamp;
  t.child_frame_id = child;
  return t;
}

// The cloud's valid points moved by T, as an unorganised x y z cloud in `frame`.
sensor_msgs::PointCloud2 movedCloud(const sensor_msgs::PointCloud2& in, const Transform& T,
                                    const std::string& frame) {
  std::vector<Eigen::Vector3f> pts;
  sensor_msgs::PointCloud2ConstIterator<float> x(in, "x"), y(in, "y"), z(in, "z");
  for (; x != x.end(); ++x, ++y, ++z) {
    if (std::isfinite(*x)) pts.push_back((T * Eigen::Vector3d(*x, *y, *z)).cast<float>());
  }
  sensor_msgs::PointCloud2 c;
  c.header = in.header;
  c.header.frame_id = frame;
  sensor_msgs::PointCloud2Modifier mod(c);
  mod.setPointCloud2FieldsByString(1, "xyz");
  mod.resize(pts.size());
  sensor_msgs::PointCloud2Iterator<float> ox(c, "x"), oy(c, "y"), oz(c, "z");
  for (const auto& p : pts) {
    *ox = p.x();
    *oy = p.y();
    *oz = p.z();
    ++ox, ++oy, ++oz;
  }
  return c;
}

TEST(MissionHandoff, GroundDeploysHandsOffAndTheAerialPlannerExploresBeyondTheBarrier) {
  ros::NodeHandle nh, pnh("~");
  const std::string world = pnh.param<std::string>("world", "stairs_gallery");
  me::SimBagConfig bag_config;
  bag_config.world_file = std::string(ME_SOURCE_DIR) + "/config/worlds/" + world + ".yaml";
  bag_config.duration_s = pnh.param("duration_s", 45.0);
  bag_config.speed_mps = pnh.param("speed_mps", 1.0);
  bag_config.lidar_rate_hz = pnh.param("lidar_rate_hz", 2.0);
  bag_config.camera_rate_hz = pnh.param("camera_rate_hz", 2.0);
  bag_config.out = pnh.param<std::string>("bag", "/tmp/me_mission_handoff.bag");
  const double rate = pnh.param("rate", 1.0);
  const double extra_s = pnh.param("extra_s", 20.0);  // after the bag: the drone's flight
  me::writeSimBag(bag_config);

  Observed seen;
  auto keep = [&seen](auto* slot) {
    return [&seen, slot](const auto& m) {
      std::lock_guard<std::mutex> lock(seen.mutex);
      *slot = *m;
    };
  };
  auto ground_log_sub = nh.subscribe<mmsg::HandoffLog>(
      "/ground/handoff_log", 10, [&seen](const mmsg::HandoffLog::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(seen.mutex);
        seen.ground_logs.push_back(*m);
      });
  auto aerial_log_sub = nh.subscribe<mmsg::HandoffLog>(
      "/aerial/handoff_log", 10, [&seen](const mmsg::HandoffLog::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(seen.mutex);
        seen.aerial_logs.push_back(*m);
      });
  auto gz =
      nh.subscribe<mmsg::DeploymentZone>("/ground/deployment_zone", 2, keep(&seen.ground_zone));
  auto az =
      nh.subscribe<mmsg::DeploymentZone>("/aerial/deployment_zone", 2, keep(&seen.aerial_zone));
  auto au =
      nh.subscribe<mmsg::NavigationGraph>("/aerial/unified_graph", 2, keep(&seen.aerial_unified));
  auto al = nh.subscribe<mmsg::NavigationGraph>("/aerial/local_graph", 2, keep(&seen.aerial_local));
  auto gs = nh.subscribe<std_msgs::String>("/ground/status", 2,
                                           [&seen](const std_msgs::String::ConstPtr& m) {
                                             std::lock_guard<std::mutex> lock(seen.mutex);
                                             seen.ground_status = m->data;
                                           });
  ros::AsyncSpinner spinner(2);
  spinner.start();

  auto clock_pub = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  auto tf_pub = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
  auto tf_static_pub = nh.advertise<tf2_msgs::TFMessage>("/tf_static", 1, true);
  auto aerial_points_pub = nh.advertise<sensor_msgs::PointCloud2>("/aerial/lidar/points", 2);
  std::map<std::string, ros::Publisher> pubs;
  pubs["/ground/lidar/points"] = nh.advertise<sensor_msgs::PointCloud2>("/ground/lidar/points", 2);
  for (const char* t :
       {"/ground/camera/color/image_raw", "/ground/camera/aligned_depth_to_color/image_raw",
        "/ground_truth/class_image"}) {
    pubs[t] = nh.advertise<sensor_msgs::Image>(t, 2);
  }
  pubs["/ground/camera/color/camera_info"] =
      nh.advertise<sensor_msgs::CameraInfo>("/ground/camera/color/camera_info", 2);

  ASSERT_TRUE(ros::service::waitForService("/aerial/colocalize", ros::Duration(60.0)));
  const ros::WallTime wait_end = ros::WallTime::now() + ros::WallDuration(60.0);
  while (pubs["/ground/lidar/points"].getNumSubscribers() < 2 ||
         aerial_points_pub.getNumSubscribers() < 2) {
    ASSERT_LT(ros::WallTime::now(), wait_end) << "the two pipelines did not subscribe";
    ros::WallDuration(0.1).sleep();
  }

  rosbag::Bag bag(bag_config.out);
  rosbag::View view(bag);
  tf2::BufferCore tf(ros::Duration(60.0));
  const ros::Time t0 = view.getBeginTime();
  const ros::WallTime w0 = ros::WallTime::now();
  std::optional<Transform> T_aodom_abase_flying;  // set once the drone takes off
  bool colocalized = false;
  std::optional<mmsg::Colocalize::Response> coloc;
  int coloc_attempts = 0;
  ros::Time last_stamp = t0;

  // The drone: aerial/odom -> aerial/base_link, riding with the Husky's LiDAR until it takes off.
  auto publishAerialTf = [&](const ros::Time& stamp) {
    Transform T_aodom_abase;
    if (T_aodom_abase_flying) {
      T_aodom_abase = *T_aodom_abase_flying;
    } else {
      try {
        T_aodom_abase = kT_map_aodom.inverse() *
                        tf2::transformToEigen(tf.lookupTransform("map", "ground/lidar", stamp));
      } catch (const tf2::TransformException&) {
        return;
      }
    }
    tf2_msgs::TFMessage m;
    m.transforms.push_back(stamped(T_aodom_abase, "aerial/odom", "aerial/base_link", stamp));
    tf_pub.publish(m);
  };
  auto takeOffIfHandedOff = [&]() {
    if (T_aodom_abase_flying) return;
    std::lock_guard<std::mutex> lock(seen.mutex);
    const bool accepted = std::any_of(
        seen.aerial_logs.begin(), seen.aerial_logs.end(),
        [](const mmsg::HandoffLog& l) { return l.outcome == mmsg::HandoffLog::ACCEPTED; });
    if (!accepted || !seen.aerial_zone) return;
    // Flown to the zone (aerial frame), 1 m above the ground robot's node height there.
    const auto& p = seen.aerial_zone->pose;
    const Transform T = Transform(
        Eigen::Translation3d(p.position.x, p.position.y, p.position.z + 1.0) *
        Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z));
    T_aodom_abase_flying = T;
    std::printf("drone takes off to the zone at (%.2f, %.2f, %.2f) in aerial/odom\n", p.position.x,
                p.position.y, p.position.z + 1.0);
  };

  for (const rosbag::MessageInstance& m : view) {
    ASSERT_TRUE(ros::ok());
    const ros::Time stamp = m.getTime();
    const double wait_s = (stamp - t0).toSec() / rate - (ros::WallTime::now() - w0).toSec();
    if (wait_s > 0) ros::WallDuration(wait_s).sleep();
    rosgraph_msgs::Clock clock;
    clock.clock = stamp;
    clock_pub.publish(clock);
    last_stamp = stamp;
    const std::string& topic = m.getTopic();
    if (topic == "/tf" || topic == "/tf_static") {
      auto msg = m.instantiate<tf2_msgs::TFMessage>();
      for (const auto& t : msg->transforms) tf.setTransform(t, "bag", topic == "/tf_static");
      if (topic == "/tf_static") {
        // One latched message holds every static transform: the bag's and the drone's LiDAR.
        msg->transforms.push_back(
            stamped(Transform::Identity(), "aerial/base_link", "aerial/lidar", stamp));
        tf_static_pub.publish(*msg);
      } else {
        tf_pub.publish(*msg);
        publishAerialTf(stamp);
      }
      continue;
    }
    auto it = pubs.find(topic);
    if (it == pubs.end()) continue;
    if (auto cloud = m.instantiate<sensor_msgs::PointCloud2>()) {
      it->second.publish(*cloud);
      takeOffIfHandedOff();
      if (T_aodom_abase_flying) continue;  // the drone's own scans are no longer the Husky's
      aerial_points_pub.publish(movedCloud(*cloud, Transform::Identity(), "aerial/lidar"));
      if (!colocalized && tf.canTransform("map", "ground/lidar", stamp)) {
        // At mission start the ground robot sends its scan in map (graph_handoff_node.md).
        ros::WallDuration(0.3).sleep();  // the aerial scan arrives first
        mmsg::Colocalize srv;
        srv.request.scan = movedCloud(
            *cloud, tf2::transformToEigen(tf.lookupTransform("map", "ground/lidar", stamp)), "map");
        ASSERT_TRUE(ros::service::call("/aerial/colocalize", srv));
        // The drone's first scans may not have reached graph_handoff yet (a subscription
        // connects asynchronously; seen once under scripts/test): ask again with the next ones.
        const bool no_scan_yet =
            !srv.response.success &&
            srv.response.message.find("no aerial scan received") != std::string::npos;
        if (!no_scan_yet || ++coloc_attempts >= 5) {
          coloc = srv.response;
          colocalized = true;
        }
      }
    } else if (auto image = m.instantiate<sensor_msgs::Image>()) {
      it->second.publish(*image);
    } else if (auto info = m.instantiate<sensor_msgs::CameraInfo>()) {
      it->second.publish(*info);
    }
  }
  bag.close();

  // After the bag: simulated time goes on while the drone plans from the zone.
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(extra_s / rate);
  auto beyond = [&]() -> int {
    std::lock_guard<std::mutex> lock(seen.mutex);
    if (!T_aodom_abase_flying || !seen.aerial_local || !seen.ground_zone) return 0;
    const auto& z = seen.ground_zone->pose;
    const Eigen::Vector3d zone(z.position.x, z.position.y, z.position.z);
    const double yaw = 2.0 * std::atan2(z.orientation.z, z.orientation.w);
    const Eigen::Vector3d dir(std::cos(yaw), std::sin(yaw), 0.0);
    int n = 0;
    for (const auto& node : seen.aerial_local->nodes) {
      const Eigen::Vector3d p_map =
          kT_map_aodom * Eigen::Vector3d(node.position.x, node.position.y, node.position.z);
      n += node.is_frontier && (p_map - zone).dot(dir) > 0.5;
    }
    return n;
  };
  while (ros::ok() && ros::WallTime::now() < end && beyond() == 0) {
    last_stamp += ros::Duration(0.02);
    rosgraph_msgs::Clock clock;
    clock.clock = last_stamp;
    clock_pub.publish(clock);
    takeOffIfHandedOff();
    publishAerialTf(last_stamp);
    ros::WallDuration(0.02 / rate).sleep();
  }

  const int frontiers_beyond = beyond();

  // 1. Co-localization recovered aerial/odom in map.
  ASSERT_TRUE(coloc.has_value());
  EXPECT_TRUE(coloc->success) << coloc->message;
  const Transform T = me::fromMsg(coloc->T_map_aerialodom);
  EXPECT_LT((T.translation() - kT_map_aodom.translation()).norm(), 0.1) << coloc->message;
  EXPECT_LT(me::rotationDistance(T, kT_map_aodom), M_PI / 180.0) << coloc->message;

  std::lock_guard<std::mutex> lock(seen.mutex);
  // 2. The ground planner declared a zone and handed the graph off, accepted once.
  ASSERT_TRUE(seen.ground_zone.has_value())
      << "no deployment zone declared by /ground/graph_planner (last status: '"
      << seen.ground_status << "')";
  ASSERT_FALSE(seen.ground_logs.empty()) << "the ground side sent no handoff";
  const mmsg::HandoffLog g = seen.ground_logs.front();
  EXPECT_EQ(g.side, "ground");
  EXPECT_EQ(g.outcome, mmsg::HandoffLog::ACCEPTED) << g.reason;
  EXPECT_GT(g.map_bytes, 0u);
  EXPECT_GT(g.frontier_count, 0u);
  // The figure: the payload is at most 2 % of the full TSDF map.
  EXPECT_LE(g.payload_to_map_ratio, 0.02)
      << g.payload_bytes << " B of graph vs " << g.map_bytes << " B of map";
  std::printf(
      "handoff %lu: %u nodes, %u edges, %u frontiers, payload %lu B, map %lu B, "
      "ratio %.5f, %u attempt(s)\n",
      static_cast<unsigned long>(g.id), g.node_count, g.edge_count, g.frontier_count,
      static_cast<unsigned long>(g.payload_bytes), static_cast<unsigned long>(g.map_bytes),
      g.payload_to_map_ratio, g.attempts);
  RecordProperty("payload_bytes", std::to_string(g.payload_bytes));
  RecordProperty("map_bytes", std::to_string(g.map_bytes));
  // 3. The aerial side logged the same handoff, with the ground's map size, applied once.
  const auto accepted_aerial = std::count_if(
      seen.aerial_logs.begin(), seen.aerial_logs.end(),
      [&](const auto& l) { return l.id == g.id && l.outcome == mmsg::HandoffLog::ACCEPTED; });
  EXPECT_EQ(accepted_aerial, 1);
  for (const auto& l : seen.aerial_logs) {
    if (l.id != g.id) continue;
    EXPECT_EQ(l.payload_bytes, g.payload_bytes);
    EXPECT_EQ(l.map_bytes, g.map_bytes);
  }
  ASSERT_TRUE(seen.aerial_unified.has_value());
  EXPECT_EQ(seen.aerial_unified->header.frame_id, "aerial/odom");
  // 4. The drone, at the zone, reports frontiers beyond the barrier.
  ASSERT_TRUE(T_aodom_abase_flying.has_value()) << "the drone never took off";
  ASSERT_TRUE(seen.aerial_local.has_value()) << "the aerial planner published no local graph";
  EXPECT_GT(frontiers_beyond, 0) << "no aerial frontier beyond the barrier among "
                                 << seen.aerial_local->nodes.size() << " local nodes";
  std::printf("aerial planner: %d frontiers beyond the barrier\n", frontiers_beyond);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_mission_handoff");
  return RUN_ALL_TESTS();
}
