// Talks to a running graph_visualizer_node: publishes a graph, checks the markers, calls describe.
#include <gtest/gtest.h>
#include <marsupial_explorer/NavigationGraph.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <visualization_msgs/MarkerArray.h>

#include <unistd.h>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <string>

namespace {

marsupial_explorer::NavigationGraph makeGraph() {
  marsupial_explorer::NavigationGraph g;
  g.header.frame_id = "map";
  g.header.stamp = ros::Time::now();
  g.level = marsupial_explorer::NavigationGraph::CANDIDATE;
  for (int i = 0; i < 4; ++i) {
    marsupial_explorer::GraphNode n;
    n.id = 10 + i;
    n.position.x = i;
    n.confidence = 0.25f * i;
    n.is_frontier = (i == 3);
    g.nodes.push_back(n);
  }
  for (int i = 1; i < 4; ++i) {
    marsupial_explorer::GraphEdge e;
    e.from_id = 9 + i;
    e.to_id = 10 + i;
    e.length_m = 1.0f;
    g.edges.push_back(e);
  }
  marsupial_explorer::GraphEdge dangling;
  dangling.from_id = 10;
  dangling.to_id = 999;
  g.edges.push_back(dangling);
  return g;
}

TEST(GraphVisualizerNode, PublishesMarkersAndDescribesTheGraph) {
  ros::NodeHandle nh;
  visualization_msgs::MarkerArray::ConstPtr markers;
  auto sub = nh.subscribe<visualization_msgs::MarkerArray>(
      "graph_markers", 1, [&](const visualization_msgs::MarkerArray::ConstPtr& m) { markers = m; });
  auto pub = nh.advertise<marsupial_explorer::NavigationGraph>("graph", 1, true);
  ASSERT_TRUE(ros::service::waitForService("/graph_visualizer/describe", ros::Duration(20.0)));

  std_srvs::Trigger before;
  ASSERT_TRUE(ros::service::call("/graph_visualizer/describe", before));
  EXPECT_FALSE(before.response.success);
  EXPECT_NE(before.response.message.find("no graph received"), std::string::npos);

  pub.publish(makeGraph());
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
  while (ros::ok() && !markers && ros::WallTime::now() < deadline) {
    ros::spinOnce();
    ros::WallDuration(0.02).sleep();
  }
  ASSERT_TRUE(markers) << "no MarkerArray on graph_markers";
  ASSERT_EQ(markers->markers.size(), 4u);  // DELETEALL, nodes, frontiers, edges
  EXPECT_EQ(markers->markers[0].action, visualization_msgs::Marker::DELETEALL);
  EXPECT_EQ(markers->markers[1].ns, "candidate/nodes");
  EXPECT_EQ(markers->markers[1].points.size(), 3u);
  EXPECT_DOUBLE_EQ(markers->markers[1].scale.x, 0.25);  // config/graph_visualizer.yaml
  EXPECT_EQ(markers->markers[2].ns, "candidate/frontiers");
  EXPECT_DOUBLE_EQ(markers->markers[2].scale.x, 0.6);
  EXPECT_EQ(markers->markers[3].points.size(), 6u);  // the dangling edge is left out
  EXPECT_EQ(markers->markers[3].header.frame_id, "map");

  std_srvs::Trigger after;
  ASSERT_TRUE(ros::service::call("/graph_visualizer/describe", after));
  EXPECT_FALSE(after.response.success);  // the graph has a dangling edge
  EXPECT_NE(after.response.message.find("level CANDIDATE: 4 nodes (1 frontiers), 4 edges"),
            std::string::npos)
      << after.response.message;
  EXPECT_NE(after.response.message.find("1 dangling edges"), std::string::npos);
}

// Runs the node binary (next to this test's) with extra arguments; returns its exit code and
// output.
std::pair<int, std::string> runNode(const std::string& args) {
  std::array<char, 4096> path{};
  const ssize_t n = readlink("/proc/self/exe", path.data(), path.size() - 1);
  std::string exe(path.data(), n > 0 ? n : 0);
  exe = exe.substr(0, exe.rfind('/')) + "/graph_visualizer_node";
  FILE* pipe = popen(("timeout 20 " + exe + " " + args + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 512> buf{};
  while (pipe && fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int status = pipe ? pclose(pipe) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

TEST(GraphVisualizerNode, BadParameterStopsTheNodeNamingIt) {
  const auto [code, out] = runNode("__name:=bad_visualizer _edge_width_m:=-0.5");
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("'edge_width_m' = -0.5 must be > 0"), std::string::npos) << out;
}

TEST(GraphVisualizerNode, WrongParameterTypeStopsTheNodeNamingIt) {
  const auto [code, out] = runNode("__name:=bad_visualizer2 _node_scale_m:=big");
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("'/bad_visualizer2/node_scale_m' has the wrong type"), std::string::npos)
      << out;
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_graph_visualizer");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
