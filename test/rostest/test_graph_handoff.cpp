// Talks to two running graph_handoff_node instances: /aerial has a prior T_map_aerialodom, /aerial2
// must be co-localized first (a real Luminar scan as both robots' scans, a known transform apart).
// GraphHandoffSimTime (graph_handoff_sim_time.test, /use_sim_time true) talks to /aerial3 while
// the clock stands still, as it does while a simulator waits for a service.
#include "luminar_scans.h"

#include <gtest/gtest.h>
#include <marsupial_explorer/Colocalize.h>
#include <marsupial_explorer/HandoffGraph.h>
#include <marsupial_explorer/HandoffLog.h>
#include <marsupial_explorer/NavigationGraph.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include <chrono>
#include <cmath>
#include <future>
#include <memory>
#include <random>
#include <thread>

namespace {

namespace mmsg = ::marsupial_explorer;

mmsg::HandoffGraph::Request validRequest(std::uint64_t id) {
  mmsg::HandoffGraph::Request r;
  r.id = id;
  r.graph.header.frame_id = "map";
  r.graph.level = mmsg::NavigationGraph::UNIFIED;
  for (int i = 0; i < 5; ++i) {
    mmsg::GraphNode n;
    n.id = 100 + i;
    n.position.x = i;
    n.position.y = 0.5 * i;
    n.position.z = 0.6;
    n.is_frontier = i >= 3;
    r.graph.nodes.push_back(n);
    if (i > 0) {
      mmsg::GraphEdge e;
      e.from_id = 99 + i;
      e.to_id = 100 + i;
      e.length_m = 1.1f;
      r.graph.edges.push_back(e);
    }
  }
  r.deployment.header.frame_id = "map";
  r.deployment.id = 1;
  r.deployment.pose.position.x = 2.0;
  r.deployment.pose.orientation.w = 1.0;
  r.deployment.frontier_ids = {103, 104};
  r.map_bytes = 4'000'000;  // what the ground side says its TSDF holds
  return r;
}

// Collects what one node instance publishes.
struct Listener {
  explicit Listener(const std::string& ns) {
    ros::NodeHandle nh(ns);
    graph_sub = nh.subscribe<mmsg::NavigationGraph>(
        "unified_graph", 10,
        [this](const mmsg::NavigationGraph::ConstPtr& m) { graphs.push_back(*m); });
    log_sub = nh.subscribe<mmsg::HandoffLog>(
        "handoff_log", 20, [this](const mmsg::HandoffLog::ConstPtr& m) { logs.push_back(*m); });
  }
  ros::Subscriber graph_sub, log_sub;
  std::vector<mmsg::NavigationGraph> graphs;
  std::vector<mmsg::HandoffLog> logs;
};

template <typename Pred>
bool spinUntil(Pred done, double timeout_s = 10.0) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && !done() && ros::WallTime::now() < deadline) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  return done();
}

mmsg::HandoffGraph::Response call(const std::string& service, mmsg::HandoffGraph::Request req) {
  mmsg::HandoffGraph srv;
  srv.request = std::move(req);
  EXPECT_TRUE(ros::service::call(service, srv));
  return srv.response;
}

TEST(GraphHandoffNode, AcceptsTransformsRefusesAndAppliesOnce) {
  Listener l("/aerial");
  ASSERT_TRUE(ros::service::waitForService("/aerial/handoff_graph", ros::Duration(30.0)));
  spinUntil([&] { return l.graph_sub.getNumPublishers() > 0 && l.log_sub.getNumPublishers() > 0; });

  const auto ok = call("/aerial/handoff_graph", validRequest(7));
  EXPECT_TRUE(ok.accepted) << ok.message;
  EXPECT_EQ(ok.frontiers_accepted, 2u);
  ASSERT_TRUE(spinUntil([&] { return l.graphs.size() == 1 && l.logs.size() == 1; }));
  // Prior T_map_aerialodom = (1, 2, 0, yaw 90°): p_aerial = R(-90°) (p_map - (1, 2, 0)).
  const auto& g = l.graphs[0];
  EXPECT_EQ(g.header.frame_id, "aerial/odom");
  ASSERT_EQ(g.nodes.size(), 5u);
  EXPECT_NEAR(g.nodes[4].position.x, 2.0 - 2.0, 1e-9);  // p_map (4, 2, 0.6)
  EXPECT_NEAR(g.nodes[4].position.y, -(4.0 - 1.0), 1e-9);
  EXPECT_NEAR(g.nodes[4].position.z, 0.6, 1e-9);
  EXPECT_NEAR(g.nodes[0].yaw, -M_PI / 2, 1e-9);
  EXPECT_EQ(g.edges.size(), 4u);
  const mmsg::HandoffLog rec = l.logs[0];
  EXPECT_EQ(rec.outcome, mmsg::HandoffLog::ACCEPTED);
  EXPECT_EQ(rec.side, "aerial");
  EXPECT_EQ(rec.id, 7u);
  EXPECT_EQ(rec.node_count, 5u);
  EXPECT_EQ(rec.edge_count, 4u);
  EXPECT_EQ(rec.frontier_count, 2u);
  EXPECT_EQ(rec.frontiers_accepted, 2u);
  EXPECT_EQ(rec.header.frame_id, "map");
  // The payload is the serialized request: 5 nodes of 57 B, 4 edges of 20 B, headers and zone.
  EXPECT_EQ(rec.payload_bytes, ros::serialization::serializationLength(validRequest(7)));
  EXPECT_GT(rec.payload_bytes, 5u * 57u + 4u * 20u);
  EXPECT_EQ(rec.map_bytes, 4'000'000u);
  EXPECT_NEAR(rec.payload_to_map_ratio, static_cast<double>(rec.payload_bytes) / 4e6, 1e-12);

  // The same id again: the first answer, not applied again.
  const auto again = call("/aerial/handoff_graph", validRequest(7));
  EXPECT_TRUE(again.accepted);
  EXPECT_EQ(again.message, ok.message);
  ASSERT_TRUE(spinUntil([&] { return l.logs.size() == 2; }));
  EXPECT_EQ(l.logs[1].outcome, mmsg::HandoffLog::REPEATED);
  EXPECT_EQ(l.logs[1].frontiers_accepted, 2u);

  // Malformed graphs: refused with the reason, nothing published.
  auto dup = validRequest(8);
  dup.graph.nodes[2].id = 101;
  auto dangling = validRequest(9);
  mmsg::GraphEdge e;
  e.from_id = 100;
  e.to_id = 999;
  dangling.graph.edges.push_back(e);
  auto nan = validRequest(10);
  nan.graph.nodes[1].position.y = std::nan("");
  const std::vector<std::pair<mmsg::HandoffGraph::Request, std::string>> bad = {
      {dup, "node id 101 is not unique"},
      {dangling, "edge 100-999 names a node that does not exist"},
      {nan, "node 101 has a non-finite pose"}};
  for (const auto& [req, reason] : bad) {
    const auto r = call("/aerial/handoff_graph", req);
    EXPECT_FALSE(r.accepted);
    EXPECT_NE(r.message.find(reason), std::string::npos) << r.message;
  }
  ASSERT_TRUE(spinUntil([&] { return l.logs.size() == 5; }));
  for (std::size_t i = 2; i < 5; ++i) {
    EXPECT_EQ(l.logs[i].outcome, mmsg::HandoffLog::REFUSED);
    EXPECT_NE(l.logs[i].reason.find(bad[i - 2].second), std::string::npos) << l.logs[i].reason;
    EXPECT_EQ(l.logs[i].frontiers_accepted, 0u);
  }
  ros::WallDuration(0.5).sleep();
  ros::spinOnce();
  EXPECT_EQ(l.graphs.size(), 1u);  // no effect of the refused ones
}

sensor_msgs::PointCloud2 toCloud(const std::vector<me::Vec3f>& pts, const std::string& frame) {
  sensor_msgs::PointCloud2 c;
  c.header.frame_id = frame;
  c.header.stamp = ros::Time::now();
  sensor_msgs::PointCloud2Modifier mod(c);
  mod.setPointCloud2FieldsByString(1, "xyz");
  mod.resize(pts.size());
  sensor_msgs::PointCloud2Iterator<float> x(c, "x"), y(c, "y"), z(c, "z");
  for (const auto& p : pts) {
    *x = p.x();
    *y = p.y();
    *z = p.z();
    ++x, ++y, ++z;
  }
  return c;
}

// The finite points of the real Luminar scan the tests use as the aerial robot's.
std::vector<me::Vec3f> aerialScan() {
  const auto scans =
      me::test::luminarScans(std::string(ME_SHARED_DATA_DIR) + "/luminar_highway_lidar.bag");
  std::vector<me::Vec3f> pts;
  for (const auto& p : scans.at(3)) {
    if (p.allFinite()) pts.push_back(p);
  }
  return pts;
}

// Calls `service` until the node has an aerial scan (it may not have received it yet). Each call
// runs on a detached thread of its own, so one that never returns fails the test within 20 s
// instead of hanging it.
void colocalizeOnceTheScanIsIn(const std::string& service, mmsg::Colocalize* srv) {
  for (int attempt = 0; attempt < 20; ++attempt) {
    auto call = std::make_shared<std::packaged_task<bool(mmsg::Colocalize*)>>(
        [service](mmsg::Colocalize* s) { return ros::service::call(service, *s); });
    auto answer = call->get_future();
    auto request = std::make_shared<mmsg::Colocalize>(*srv);
    std::thread([call, request] { (*call)(request.get()); }).detach();
    ASSERT_EQ(answer.wait_for(std::chrono::seconds(20)), std::future_status::ready)
        << service << " did not answer within 20 s";
    ASSERT_TRUE(answer.get()) << service << " could not be called";
    *srv = *request;
    if (srv->response.success ||
        srv->response.message.find("no aerial scan") == std::string::npos) {
      return;
    }
    ros::WallDuration(0.5).sleep();
  }
}

TEST(GraphHandoffNode, ColocalizesThenHandsOffInTheAerialFrame) {
  Listener l("/aerial2");
  ros::NodeHandle nh("/aerial2");
  ASSERT_TRUE(ros::service::waitForService("/aerial2/colocalize", ros::Duration(30.0)));
  ASSERT_TRUE(ros::service::waitForService("/aerial2/handoff_graph", ros::Duration(30.0)));
  // Before co-localization a handoff is refused but not remembered.
  const auto early = call("/aerial2/handoff_graph", validRequest(21));
  EXPECT_FALSE(early.accepted);
  EXPECT_NE(early.message.find("not co-localized"), std::string::npos) << early.message;

  const std::vector<me::Vec3f> aerial = aerialScan();
  const me::Transform T_map_aerial = me::makeTransformXyzYaw(-3.0, 4.0, 0.1, 2.2);
  std::mt19937 rng(17);
  const auto ground = me::test::movedCopy(aerial, T_map_aerial, 0.02f, &rng);
  auto pub = nh.advertise<sensor_msgs::PointCloud2>("aerial_points", 1, true);
  pub.publish(toCloud(aerial, "aerial/odom"));
  mmsg::Colocalize srv;
  srv.request.scan = toCloud(ground, "map");
  ASSERT_NO_FATAL_FAILURE(colocalizeOnceTheScanIsIn("/aerial2/colocalize", &srv));
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  const auto& t = srv.response.T_map_aerialodom.translation;
  EXPECT_NEAR(t.x, -3.0, 0.1);
  EXPECT_NEAR(t.y, 4.0, 0.1);
  EXPECT_GT(srv.response.fitness, 0.0);

  const auto r = call("/aerial2/handoff_graph", validRequest(21));
  EXPECT_TRUE(r.accepted) << r.message;
  ASSERT_TRUE(spinUntil([&] { return !l.graphs.empty(); }));
  // p_aerial = T_map_aerial⁻¹ p_map, node 104 at (4, 2, 0.6) in map.
  const me::Vec3d expected = T_map_aerial.inverse() * me::Vec3d(4.0, 2.0, 0.6);
  const auto& p = l.graphs[0].nodes[4].position;
  EXPECT_NEAR(p.x, expected.x(), 0.3);
  EXPECT_NEAR(p.y, expected.y(), 0.3);
  EXPECT_EQ(l.graphs[0].header.frame_id, "aerial/odom");

  // Clouds whose data is shorter than width x height x point_step, as the aerial scan and as the
  // ground scan (the node used to die of both): refused with the reason, the node answers and
  // keeps its last good aerial scan.
  sensor_msgs::PointCloud2 short_aerial = toCloud(aerial, "aerial/odom");
  short_aerial.data.resize(short_aerial.data.size() / 2);
  pub.publish(short_aerial);
  ros::WallDuration(1.0).sleep();
  mmsg::Colocalize bad;
  bad.request.scan = toCloud(ground, "map");
  bad.request.scan.data.clear();
  ASSERT_TRUE(ros::service::call("/aerial2/colocalize", bad)) << "the node died";
  EXPECT_FALSE(bad.response.success);
  EXPECT_NE(bad.response.message.find("ground scan is malformed: data has 0 bytes"),
            std::string::npos)
      << bad.response.message;
  mmsg::Colocalize again;
  again.request.scan = toCloud(ground, "map");
  ASSERT_TRUE(ros::service::call("/aerial2/colocalize", again)) << "the node died";
  EXPECT_TRUE(again.response.success) << again.response.message;
}

// The aerial scan arrives in a frame whose TF comes only later, and simulated time does not move:
// the scan must wait for its transform without holding the services (a TF wait on simulated time
// would never end, and colocalize would never answer).
TEST(GraphHandoffSimTime, AnswersWhileAScanWaitsForItsTfOnAStoppedClock) {
  ASSERT_TRUE(ros::Time::isSimTime());
  ros::NodeHandle nh;
  auto clock_pub = nh.advertise<rosgraph_msgs::Clock>("/clock", 1, true);
  const ros::Time stamp(100.0);
  rosgraph_msgs::Clock clock;
  clock.clock = stamp;
  clock_pub.publish(clock);  // latched; the clock stays at 100 s for the whole test
  ASSERT_TRUE(ros::service::waitForService("/aerial3/colocalize", ros::Duration(30.0)));

  const std::vector<me::Vec3f> lidar = aerialScan();
  const me::Transform T_aodom_lidar = me::makeTransformXyzYaw(0.5, -1.0, 0.3, 0.7);
  const me::Transform T_map_aerial = me::makeTransformXyzYaw(-3.0, 4.0, 0.1, 2.2);
  std::mt19937 rng(5);
  const auto ground = me::test::movedCopy(lidar, T_map_aerial * T_aodom_lidar, 0.02f, &rng);

  auto scan_pub = nh.advertise<sensor_msgs::PointCloud2>("/aerial3/aerial_points", 1, true);
  auto tf_pub = nh.advertise<tf2_msgs::TFMessage>("/tf", 10);
  const ros::WallTime wait_end = ros::WallTime::now() + ros::WallDuration(30.0);
  while (scan_pub.getNumSubscribers() == 0 || tf_pub.getNumSubscribers() == 0) {
    ASSERT_LT(ros::WallTime::now(), wait_end) << "graph_handoff did not subscribe";
    ros::WallDuration(0.05).sleep();
  }
  sensor_msgs::PointCloud2 scan = toCloud(lidar, "aerial/lidar");
  scan.header.stamp = stamp;
  scan_pub.publish(scan);
  ros::WallDuration(1.0).sleep();  // the scan is in; its frame is still unknown

  tf2_msgs::TFMessage tf;
  geometry_msgs::TransformStamped t = tf2::eigenToTransform(T_aodom_lidar);
  t.header.frame_id = "aerial/odom";
  t.header.stamp = stamp;
  t.child_frame_id = "aerial/lidar";
  tf.transforms.push_back(t);
  tf_pub.publish(tf);

  mmsg::Colocalize srv;
  srv.request.scan = toCloud(ground, "map");
  srv.request.scan.header.stamp = stamp;
  // The TF may not have reached the node at the first call: it answers "no aerial scan" then.
  ASSERT_NO_FATAL_FAILURE(colocalizeOnceTheScanIsIn("/aerial3/colocalize", &srv))
      << "while the clock stood still";
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  const auto& tr = srv.response.T_map_aerialodom.translation;
  EXPECT_NEAR(tr.x, -3.0, 0.1);
  EXPECT_NEAR(tr.y, 4.0, 0.1);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_graph_handoff");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
