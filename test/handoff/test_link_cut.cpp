// Two hosts, one master, the radio link cut during the handoff. The
// test makes two network namespaces joined by a veth pair — "ground" 10.213.0.1 (rosmaster and
// the ground side's HandoffClient) and "aerial" 10.213.0.2 (graph_handoff_node) — each process
// with its own ROS_IP. The ground side submits a handoff while the link is down (the drone's end
// of the veth pair is down: frames vanish, as on a radio fade); the link comes back after
// kCutS; the handoff must complete exactly once: accepted, applied once (one unified_graph, one
// ACCEPTED record on /aerial/handoff_log), nothing lost. Needs root (ip netns); skipped without.
//
// The same binary is the ground-side program: `test_link_cut --ground-client <result file>`,
// started by the test inside the ground namespace.
#include "marsupial_explorer/ros/handoff_client.h"

#include <gtest/gtest.h>
#include <marsupial_explorer/HandoffLog.h>
#include <marsupial_explorer/NavigationGraph.h>
#include <ros/ros.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace {

constexpr char kNsGround[] = "me_lc_g";
constexpr char kNsAerial[] = "me_lc_a";
constexpr char kIpGround[] = "10.213.0.1";
constexpr char kIpAerial[] = "10.213.0.2";
constexpr char kMaster[] = "http://10.213.0.1:11611";
constexpr double kCutS = 4.0;

std::string self_exe;

int sh(const std::string& cmd) { return std::system(cmd.c_str()); }

std::string inNs(const char* ns, const char* ip, const std::string& cmd) {
  return std::string("ip netns exec ") + ns + " env ROS_IP=" + ip + " ROS_MASTER_URI=" + kMaster +
         " ROS_HOME=/tmp/me_link_cut " + cmd;
}

me::HandoffRequest request(std::uint64_t id) {
  me::HandoffRequest r;
  r.id = me::HandoffId(id);
  r.graph.header.frame_id = "map";
  r.graph.level = me::GraphLevel::kUnified;
  for (int i = 0; i < 4; ++i) {
    me::GraphNode n;
    n.id = me::NodeId(500 + i);
    n.position = me::Vec3d(i, 0.0, 0.6);
    n.is_frontier = i == 3;
    r.graph.nodes.push_back(n);
    if (i > 0) r.graph.edges.push_back({me::NodeId(499 + i), me::NodeId(500 + i), 1.0f});
  }
  r.deployment.header.frame_id = "map";
  r.deployment.id = me::ZoneId(1);
  r.deployment.position = me::Vec3d(2.0, 0.0, 0.6);
  r.deployment.frontier_ids = {me::NodeId(503)};
  return r;
}

// The ground-side program: waits for the service, writes "ready", waits for "go" (the link is
// down by then), submits, waits for the answer, then reports what both sides published.
int groundClient(const std::string& dir) {
  ros::NodeHandle nh("ground");
  int accepted_logs = 0, aerial_logs = 0, ground_logs = 0, graphs = 0;
  std::uint32_t ground_attempts = 0;
  auto a = nh.subscribe<marsupial_explorer::HandoffLog>(
      "/aerial/handoff_log", 10, [&](const marsupial_explorer::HandoffLog::ConstPtr& m) {
        ++aerial_logs;
        accepted_logs += m->outcome == marsupial_explorer::HandoffLog::ACCEPTED;
      });
  auto g = nh.subscribe<marsupial_explorer::HandoffLog>(
      "handoff_log", 10, [&](const marsupial_explorer::HandoffLog::ConstPtr& m) {
        ++ground_logs;
        ground_attempts = m->attempts;
      });
  auto u = nh.subscribe<marsupial_explorer::NavigationGraph>(
      "/aerial/unified_graph", 10,
      [&](const marsupial_explorer::NavigationGraph::ConstPtr&) { ++graphs; });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  me::HandoffClient::Config config;
  config.service = "/aerial/handoff_graph";
  config.initial_backoff_s = 0.5;
  config.max_backoff_s = 2.0;
  config.max_attempts = 40;
  me::HandoffClient client(nh, config);
  if (!ros::service::waitForService("/aerial/handoff_graph", ros::Duration(30.0))) return 3;
  for (int i = 0; i < 100 && (a.getNumPublishers() == 0 || u.getNumPublishers() == 0); ++i) {
    ros::WallDuration(0.1).sleep();
  }
  std::ofstream(dir + "/ready") << "ready\n";
  while (std::ifstream(dir + "/go").fail()) ros::WallDuration(0.05).sleep();
  client.submit(request(42), 123456);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  me::HandoffClient::Outcome o = client.outcome();
  while (o.state == me::HandoffClient::State::kSending && ros::WallTime::now() < deadline) {
    ros::WallDuration(0.05).sleep();
    o = client.outcome();
  }
  ros::WallDuration(2.0).sleep();  // late or repeated records would arrive now
  std::ofstream(dir + "/result") << me::handoffStateName(o.state) << " " << o.attempts << " "
                                 << aerial_logs << " " << accepted_logs << " " << ground_logs << " "
                                 << ground_attempts << " " << graphs << "\n";
  return 0;
}

class LinkCut : public ::testing::Test {
 protected:
  void TearDown() override {
    for (pid_t p : {client_, aerial_, master_}) {
      if (p > 0) sh("kill " + std::to_string(p) + " 2>/dev/null");
    }
    sh(std::string("ip netns delete ") + kNsGround + " 2>/dev/null");
    sh(std::string("ip netns delete ") + kNsAerial + " 2>/dev/null");
  }
  // Starts `cmd` in the background; returns its pid (of the ip netns exec wrapper's exec chain).
  static pid_t spawn(const std::string& cmd, const std::string& log) {
    const std::string line = cmd + " > " + log + " 2>&1 & echo $!";
    FILE* f = popen(line.c_str(), "r");
    int pid = 0;
    if (f) {
      if (std::fscanf(f, "%d", &pid) != 1) pid = 0;
      pclose(f);
    }
    return pid;
  }
  pid_t master_ = 0, aerial_ = 0, client_ = 0;
};

TEST_F(LinkCut, HandoffCompletesOnceAfterTheLinkIsRestored) {
  if (geteuid() != 0 || sh("ip netns add me_lc_probe 2>/dev/null") != 0) {
    GTEST_SKIP() << "needs root and network namespaces (ip netns add)";
  }
  sh("ip netns delete me_lc_probe");
  sh(std::string("ip netns delete ") + kNsGround + " 2>/dev/null");
  sh(std::string("ip netns delete ") + kNsAerial + " 2>/dev/null");
  const std::string g = kNsGround, a = kNsAerial;
  ASSERT_EQ(sh("ip netns add " + g + " && ip netns add " + a + " && ip link add me_lc_vg netns " +
               g + " type veth peer name me_lc_va netns " + a + " && ip -n " + g + " addr add " +
               kIpGround + "/24 dev me_lc_vg && ip -n " + a + " addr add " + kIpAerial +
               "/24 dev me_lc_va && ip -n " + g + " link set lo up && ip -n " + a +
               " link set lo up && ip -n " + g + " link set me_lc_vg up && ip -n " + a +
               " link set me_lc_va up"),
            0);
  const std::string dir = "/tmp/me_link_cut";
  sh("rm -rf " + dir + " && mkdir -p " + dir);

  master_ = spawn(inNs(kNsGround, kIpGround, "rosmaster --core -p 11611"), dir + "/master.log");
  std::this_thread::sleep_for(std::chrono::seconds(2));
  // The prior T_map_aerialodom (a list: not settable as a _param on the command line).
  ASSERT_EQ(sh(inNs(kNsAerial, kIpAerial,
                    "rosparam set /aerial/graph_handoff/T_map_aerialodom '[1.0, 2.0, 0.0, 0.5]'")),
            0);
  aerial_ = spawn(inNs(kNsAerial, kIpAerial,
                       "env ROS_NAMESPACE=aerial " + std::string(ME_GRAPH_HANDOFF_NODE) +
                           " __name:=graph_handoff"),
                  dir + "/aerial.log");
  client_ =
      spawn(inNs(kNsGround, kIpGround, self_exe + " --ground-client " + dir), dir + "/client.log");
  for (int i = 0; i < 600 && std::ifstream(dir + "/ready").fail(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_FALSE(std::ifstream(dir + "/ready").fail()) << "the ground client never got ready";

  // Cut the link at the drone's end, start the handoff, restore the link kCutS later.
  ASSERT_EQ(sh("ip -n " + a + " link set me_lc_va down"), 0);
  std::ofstream(dir + "/go") << "go\n";
  std::this_thread::sleep_for(std::chrono::duration<double>(kCutS));
  ASSERT_EQ(sh("ip -n " + a + " link set me_lc_va up"), 0);

  for (int i = 0; i < 900 && std::ifstream(dir + "/result").fail(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  std::ifstream result(dir + "/result");
  ASSERT_FALSE(result.fail()) << "no result from the ground client";
  std::string state;
  int attempts = 0, aerial_logs = 0, accepted_logs = 0, ground_logs = 0, ground_attempts = 0,
      graphs = 0;
  result >> state >> attempts >> aerial_logs >> accepted_logs >> ground_logs >> ground_attempts >>
      graphs;
  std::printf(
      "link cut %.1f s: %s after %d attempts; aerial records %d (%d accepted), ground "
      "records %d, unified graphs %d\n",
      kCutS, state.c_str(), attempts, aerial_logs, accepted_logs, ground_logs, graphs);
  EXPECT_EQ(state, "accepted");
  EXPECT_GE(attempts, 2) << "the cut did not make the first call fail";
  EXPECT_EQ(accepted_logs, 1) << "applied once";
  EXPECT_EQ(graphs, 1) << "the graph is published once";
  EXPECT_EQ(ground_logs, 1);
  EXPECT_EQ(ground_attempts, attempts);
}

}  // namespace

int main(int argc, char** argv) {
  char exe[4096] = {0};
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof(exe) - 1);
  self_exe = n > 0 ? std::string(exe, static_cast<std::size_t>(n)) : std::string(argv[0]);
  if (argc == 3 && std::string(argv[1]) == "--ground-client") {
    const std::string dir = argv[2];
    ros::init(argc, argv, "ground_handoff_client");
    return groundClient(dir);
  }
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
