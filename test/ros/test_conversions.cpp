// Every message converts to its core type and back exactly (compared as serialized bytes, so NaN
// layers must come back bit for bit), and malformed messages are refused.
#include "marsupial_explorer/ros/conversions.h"
#include "marsupial_explorer/ros/diagnostics.h"
#include "marsupial_explorer/ros/graph_markers.h"

#include "marsupial_explorer/common/transform.h"

#include <gtest/gtest.h>
#include <ros/serialization.h>

#include <random>

namespace me {
namespace {

template <typename M>
std::vector<std::uint8_t> bytesOf(const M& m) {
  const std::uint32_t n = ros::serialization::serializationLength(m);
  std::vector<std::uint8_t> buf(n);
  ros::serialization::OStream s(buf.data(), n);
  ros::serialization::serialize(s, m);
  return buf;
}

template <typename M>
void expectMsgRoundTrip(const M& m) {
  EXPECT_EQ(bytesOf(toMsg(fromMsg(m))), bytesOf(m));
}

std_msgs::Header header(const char* frame, std::uint32_t sec, std::uint32_t nsec) {
  std_msgs::Header h;
  h.frame_id = frame;
  h.stamp = ros::Time(sec, nsec);
  return h;
}

mmsg::GraphNode nodeMsg(std::uint64_t id, std::mt19937& rng, bool unknown) {
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  mmsg::GraphNode n;
  n.id = id;
  n.position.x = u(rng);
  n.position.y = u(rng);
  n.position.z = u(rng);
  n.yaw = u(rng) / 20.0;
  n.volumetric_gain = 0.37f;
  n.trav_geometric = unknown ? std::nanf("") : 0.81f;
  n.trav_semantic = unknown ? std::nanf("") : 0.12f;
  n.confidence = unknown ? std::nanf("") : 0.64f;
  n.is_frontier = unknown;
  return n;
}

mmsg::NavigationGraph graphMsg(std::uint8_t level) {
  std::mt19937 rng(3);
  mmsg::NavigationGraph g;
  g.header = header("map", 1700000000, 123456789);
  g.level = level;
  for (std::uint64_t i = 0; i < 20; ++i) g.nodes.push_back(nodeMsg(1000 + i, rng, i % 3 == 0));
  for (std::uint64_t i = 1; i < 20; ++i) {
    mmsg::GraphEdge e;
    e.from_id = 1000 + i - 1;
    e.to_id = 1000 + i;
    e.length_m = 0.5f * i;
    g.edges.push_back(e);
  }
  return g;
}

mmsg::DeploymentZone zoneMsg() {
  mmsg::DeploymentZone z;
  z.header = header("map", 42, 7);
  z.id = 9;
  z.pose.position.x = 3.25;
  z.pose.position.y = -1.5;
  z.pose.position.z = 0.125;
  z.pose.orientation.z = std::sin(0.35);
  z.pose.orientation.w = std::cos(0.35);
  z.path_confidence = 0.21f;
  z.frontier_ids = {1005, 1019, 77};
  z.reason = "stairs: step 0.32 m > h_crit 0.15 m";
  return z;
}

TEST(Conversions, NavigationGraphRoundTripsAtEveryLevel) {
  for (std::uint8_t level = 0; level <= kMaxGraphLevel; ++level)
    expectMsgRoundTrip(graphMsg(level));
  const NavigationGraph core = fromMsg(graphMsg(mmsg::NavigationGraph::UNIFIED));
  EXPECT_EQ(core.level, GraphLevel::kUnified);
  EXPECT_EQ(core.nodes.size(), 20u);
  EXPECT_EQ(core.header.frame_id, "map");
  EXPECT_EQ(core.header.stamp_ns, 1700000000123456789ull);
  EXPECT_TRUE(std::isnan(core.nodes[0].confidence));
  EXPECT_EQ(core.edges[3].from, NodeId(1003));
}

TEST(Conversions, NavigationGraphWithUnknownLevelIsRefused) {
  EXPECT_THROW(fromMsg(graphMsg(5)), std::invalid_argument);
}

TEST(Conversions, NodeEdgePathZoneRoundTrip) {
  std::mt19937 rng(11);
  expectMsgRoundTrip(nodeMsg(5, rng, false));
  expectMsgRoundTrip(nodeMsg(6, rng, true));
  expectMsgRoundTrip(graphMsg(0).edges[4]);
  mmsg::CandidatePath p;
  p.node_ids = {4, 8, 15, 16, 23, 42};
  p.confidence = 0.42f;
  p.penalized = true;
  expectMsgRoundTrip(p);
  expectMsgRoundTrip(zoneMsg());
}

TEST(Conversions, TraversabilityGridRoundTripKeepsNaNLayers) {
  mmsg::TraversabilityGrid m;
  m.header = header("ground/odom", 10, 20);
  m.resolution_m = 0.04;
  m.origin.x = -5.0;
  m.origin.y = -4.96;
  m.origin.z = 0.3;
  m.size_x = 7;
  m.size_y = 5;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (auto* layer : {&m.elevation, &m.variance, &m.slope_rad, &m.roughness_m, &m.step_m, &m.risk,
                      &m.traversability}) {
    for (int i = 0; i < 35; ++i) layer->push_back(i % 4 == 0 ? std::nanf("") : u(rng));
  }
  m.traversability[3] = -std::numeric_limits<float>::infinity();
  expectMsgRoundTrip(m);
  const TraversabilityGrid g = fromMsg(m);
  EXPECT_EQ(g.geometry.size_x, 7);
  EXPECT_TRUE(std::isnan(g.elevation[0]));
  EXPECT_EQ(g.index(2, 1), 9u);
}

TEST(Conversions, MalformedTraversabilityGridIsRefused) {
  mmsg::TraversabilityGrid m;
  m.resolution_m = 0.1;
  m.size_x = 3;
  m.size_y = 3;
  for (auto* layer : {&m.elevation, &m.variance, &m.slope_rad, &m.roughness_m, &m.step_m, &m.risk,
                      &m.traversability}) {
    layer->assign(9, 0.0f);
  }
  EXPECT_NO_THROW(fromMsg(m));
  m.step_m.resize(8);
  EXPECT_THROW(fromMsg(m), std::invalid_argument);
  m.step_m.resize(9);
  m.resolution_m = -0.1;
  EXPECT_THROW(fromMsg(m), std::invalid_argument);
  m.resolution_m = 0.1;
  m.size_x = 4000000000u;
  EXPECT_THROW(fromMsg(m), std::invalid_argument);
}

TEST(Conversions, VoxelBlockArrayRoundTrip) {
  mmsg::VoxelBlockArray m;
  m.header = header("map", 1, 2);
  m.voxel_size_m = 0.1f;
  m.voxels_per_side = 16;
  m.full_map = true;
  for (int i = 0; i < 3; ++i) {
    mmsg::VoxelBlock b;
    b.index_x = -i;
    b.index_y = 2 * i;
    b.index_z = 100000 + i;
    for (int k = 0; k < 64 * (i + 1); ++k) b.data.push_back(static_cast<std::uint8_t>(k * 7 + i));
    m.blocks.push_back(b);
  }
  expectMsgRoundTrip(m);
}

TEST(Conversions, ServicesRoundTrip) {
  mmsg::HandoffGraph::Request req;
  req.id = 77;
  req.graph = graphMsg(mmsg::NavigationGraph::UNIFIED);
  req.deployment = zoneMsg();
  expectMsgRoundTrip(req);
  mmsg::HandoffGraph::Response res;
  res.accepted = true;
  res.message = "ok";
  res.frontiers_accepted = 3;
  expectMsgRoundTrip(res);
  mmsg::QueryFootprint::Response fp;
  fp.trav_avg = std::nanf("");
  fp.trav_min = std::nanf("");
  fp.unknown_fraction = 1.0f;
  fp.cell_count = 384;
  expectMsgRoundTrip(fp);
}

TEST(Conversions, TransformRoundTrip) {
  const Transform T = makeTransform(Vec3d(1.5, -2.0, 0.25),
                                    Quatd(Eigen::AngleAxisd(0.4, Vec3d(1, 2, 3).normalized())));
  const Transform back = fromMsg(toMsg(T));
  EXPECT_TRUE(back.isApprox(T, 1e-12));
  geometry_msgs::Transform bad = toMsg(T);
  bad.rotation.w = bad.rotation.x = bad.rotation.y = bad.rotation.z = 0.0;
  EXPECT_THROW(fromMsg(bad), std::invalid_argument);
  bad = toMsg(T);
  bad.translation.y = std::nan("");
  EXPECT_THROW(fromMsg(bad), std::invalid_argument);
}

TEST(Diagnostics, AddValueFormatsNumbersAndKeepsOrder) {
  diagnostic_msgs::DiagnosticStatus s;
  addValue(&s, "count", 42.0);
  addValue(&s, "mean_ms", 1.5);
  addValue(&s, "state", "ok");
  ASSERT_EQ(s.values.size(), 3u);
  EXPECT_EQ(s.values[0].key, "count");
  EXPECT_EQ(s.values[0].value, "42");
  EXPECT_EQ(s.values[1].value, "1.5");
  EXPECT_EQ(s.values[2].value, "ok");
}

TEST(GraphMarkers, CylinderMarkerIsUprightAtItsCentre) {
  std_msgs::Header h;
  h.frame_id = "map";
  const auto m =
      cylinderMarker(h, "keep_outs", 7, Vec3d(1, -2, 0.5), 0.6, 2.0, Rgb{0.9f, 0, 0}, 0.4f);
  EXPECT_EQ(m.header.frame_id, "map");
  EXPECT_EQ(m.ns, "keep_outs");
  EXPECT_EQ(m.id, 7);
  EXPECT_EQ(m.type, visualization_msgs::Marker::CYLINDER);
  EXPECT_EQ(m.action, visualization_msgs::Marker::ADD);
  EXPECT_DOUBLE_EQ(m.pose.position.x, 1.0);
  EXPECT_DOUBLE_EQ(m.pose.position.y, -2.0);
  EXPECT_DOUBLE_EQ(m.pose.position.z, 0.5);
  EXPECT_DOUBLE_EQ(m.pose.orientation.w, 1.0);
  EXPECT_DOUBLE_EQ(m.scale.x, 0.6);
  EXPECT_DOUBLE_EQ(m.scale.y, 0.6);
  EXPECT_DOUBLE_EQ(m.scale.z, 2.0);
  EXPECT_FLOAT_EQ(m.color.r, 0.9f);
  EXPECT_FLOAT_EQ(m.color.a, 0.4f);
}

}  // namespace
}  // namespace me
