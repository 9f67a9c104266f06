#include "marsupial_explorer/ros/conversions.h"

#include "marsupial_explorer/common/transform.h"

#include <stdexcept>
#include <string>

namespace me {

std_msgs::Header toMsg(const Header& h) {
  std_msgs::Header m;
  m.frame_id = h.frame_id;
  m.stamp.fromNSec(h.stamp_ns);
  return m;
}

Header fromMsg(const std_msgs::Header& m) { return Header{m.frame_id, m.stamp.toNSec()}; }

geometry_msgs::Transform toMsg(const Transform& T) {
  geometry_msgs::Transform m;
  m.translation.x = T.translation().x();
  m.translation.y = T.translation().y();
  m.translation.z = T.translation().z();
  const Quatd q(T.linear());
  m.rotation.x = q.x();
  m.rotation.y = q.y();
  m.rotation.z = q.z();
  m.rotation.w = q.w();
  return m;
}

Transform fromMsg(const geometry_msgs::Transform& m) {
  const Vec3d t(m.translation.x, m.translation.y, m.translation.z);
  if (!t.allFinite()) throw std::invalid_argument("Transform: translation is not finite");
  return makeTransform(t, Quatd(m.rotation.w, m.rotation.x, m.rotation.y, m.rotation.z));
}

mmsg::GraphNode toMsg(const GraphNode& n) {
  mmsg::GraphNode m;
  m.id = n.id.value();
  m.position.x = n.position.x();
  m.position.y = n.position.y();
  m.position.z = n.position.z();
  m.yaw = n.yaw;
  m.volumetric_gain = n.volumetric_gain;
  m.trav_geometric = n.trav_geometric;
  m.trav_semantic = n.trav_semantic;
  m.confidence = n.confidence;
  m.is_frontier = n.is_frontier;
  return m;
}

GraphNode fromMsg(const mmsg::GraphNode& m) {
  GraphNode n;
  n.id = NodeId(m.id);
  n.position = Vec3d(m.position.x, m.position.y, m.position.z);
  n.yaw = m.yaw;
  n.volumetric_gain = m.volumetric_gain;
  n.trav_geometric = m.trav_geometric;
  n.trav_semantic = m.trav_semantic;
  n.confidence = m.confidence;
  n.is_frontier = m.is_frontier;
  return n;
}

mmsg::GraphEdge toMsg(const GraphEdge& e) {
  mmsg::GraphEdge m;
  m.from_id = e.from.value();
  m.to_id = e.to.value();
  m.length_m = e.length_m;
  return m;
}

GraphEdge fromMsg(const mmsg::GraphEdge& m) {
  return GraphEdge{NodeId(m.from_id), NodeId(m.to_id), m.length_m};
}

mmsg::NavigationGraph toMsg(const NavigationGraph& g) {
  mmsg::NavigationGraph m;
  m.header = toMsg(g.header);
  m.level = static_cast<std::uint8_t>(g.level);
  m.nodes.reserve(g.nodes.size());
  for (const auto& n : g.nodes) m.nodes.push_back(toMsg(n));
  m.edges.reserve(g.edges.size());
  for (const auto& e : g.edges) m.edges.push_back(toMsg(e));
  return m;
}

NavigationGraph fromMsg(const mmsg::NavigationGraph& m) {
  if (m.level > kMaxGraphLevel) {
    throw std::invalid_argument("NavigationGraph: unknown level " + std::to_string(m.level));
  }
  NavigationGraph g;
  g.header = fromMsg(m.header);
  g.level = static_cast<GraphLevel>(m.level);
  g.nodes.reserve(m.nodes.size());
  for (const auto& n : m.nodes) g.nodes.push_back(fromMsg(n));
  g.edges.reserve(m.edges.size());
  for (const auto& e : m.edges) g.edges.push_back(fromMsg(e));
  return g;
}

namespace {
template <typename Id>
std::vector<std::uint64_t> idsToMsg(const std::vector<Id>& ids) {
  std::vector<std::uint64_t> out;
  out.reserve(ids.size());
  for (const auto& id : ids) out.push_back(id.value());
  return out;
}
template <typename Id>
std::vector<Id> idsFromMsg(const std::vector<std::uint64_t>& ids) {
  std::vector<Id> out;
  out.reserve(ids.size());
  for (auto v : ids) out.emplace_back(v);
  return out;
}
}  // namespace

mmsg::CandidatePath toMsg(const CandidatePath& p) {
  mmsg::CandidatePath m;
  m.node_ids = idsToMsg(p.node_ids);
  m.confidence = p.confidence;
  m.penalized = p.penalized;
  return m;
}

CandidatePath fromMsg(const mmsg::CandidatePath& m) {
  return CandidatePath{idsFromMsg<NodeId>(m.node_ids), m.confidence, m.penalized != 0};
}

mmsg::DeploymentZone toMsg(const DeploymentZone& z) {
  mmsg::DeploymentZone m;
  m.header = toMsg(z.header);
  m.id = z.id.value();
  m.pose.position.x = z.position.x();
  m.pose.position.y = z.position.y();
  m.pose.position.z = z.position.z();
  m.pose.orientation.x = z.orientation.x();
  m.pose.orientation.y = z.orientation.y();
  m.pose.orientation.z = z.orientation.z();
  m.pose.orientation.w = z.orientation.w();
  m.path_confidence = z.path_confidence;
  m.frontier_ids = idsToMsg(z.frontier_ids);
  m.reason = z.reason;
  return m;
}

DeploymentZone fromMsg(const mmsg::DeploymentZone& m) {
  DeploymentZone z;
  z.header = fromMsg(m.header);
  z.id = ZoneId(m.id);
  z.position = Vec3d(m.pose.position.x, m.pose.position.y, m.pose.position.z);
  z.orientation =
      Quatd(m.pose.orientation.w, m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z);
  z.path_confidence = m.path_confidence;
  z.frontier_ids = idsFromMsg<NodeId>(m.frontier_ids);
  z.reason = m.reason;
  return z;
}

mmsg::TraversabilityGrid toMsg(const TraversabilityGrid& g) {
  const std::string problem = g.validate();
  if (!problem.empty()) throw std::invalid_argument("TraversabilityGrid: " + problem);
  mmsg::TraversabilityGrid m;
  m.header = toMsg(g.header);
  m.resolution_m = g.geometry.resolution_m;
  m.origin.x = g.geometry.origin_m.x();
  m.origin.y = g.geometry.origin_m.y();
  m.origin.z = g.origin_z_m;
  m.size_x = static_cast<std::uint32_t>(g.geometry.size_x);
  m.size_y = static_cast<std::uint32_t>(g.geometry.size_y);
  m.elevation = g.elevation;
  m.variance = g.variance;
  m.slope_rad = g.slope_rad;
  m.roughness_m = g.roughness_m;
  m.step_m = g.step_m;
  m.risk = g.risk;
  m.traversability = g.traversability;
  return m;
}

TraversabilityGrid fromMsg(const mmsg::TraversabilityGrid& m) {
  constexpr std::uint32_t kMaxSide = 1u << 15;  // 32768 cells per side: a sane upper bound
  if (m.size_x > kMaxSide || m.size_y > kMaxSide) {
    throw std::invalid_argument("TraversabilityGrid: size " + std::to_string(m.size_x) + " x " +
                                std::to_string(m.size_y) + " exceeds the limit");
  }
  TraversabilityGrid g;
  g.header = fromMsg(m.header);
  g.geometry.resolution_m = m.resolution_m;
  g.geometry.origin_m = Vec2d(m.origin.x, m.origin.y);
  g.origin_z_m = m.origin.z;
  g.geometry.size_x = static_cast<int>(m.size_x);
  g.geometry.size_y = static_cast<int>(m.size_y);
  g.elevation = m.elevation;
  g.variance = m.variance;
  g.slope_rad = m.slope_rad;
  g.roughness_m = m.roughness_m;
  g.step_m = m.step_m;
  g.risk = m.risk;
  g.traversability = m.traversability;
  const std::string problem = g.validate();
  if (!problem.empty()) throw std::invalid_argument("TraversabilityGrid: " + problem);
  return g;
}

mmsg::VoxelBlockArray toMsg(const VoxelBlockArray& a) {
  mmsg::VoxelBlockArray m;
  m.header = toMsg(a.header);
  m.voxel_size_m = a.voxel_size_m;
  m.voxels_per_side = a.voxels_per_side;
  m.full_map = a.full_map;
  m.blocks.reserve(a.blocks.size());
  for (const auto& b : a.blocks) {
    mmsg::VoxelBlock mb;
    mb.index_x = b.index.x();
    mb.index_y = b.index.y();
    mb.index_z = b.index.z();
    mb.data = b.data;
    m.blocks.push_back(std::move(mb));
  }
  return m;
}

VoxelBlockArray fromMsg(const mmsg::VoxelBlockArray& m) {
  VoxelBlockArray a;
  a.header = fromMsg(m.header);
  a.voxel_size_m = m.voxel_size_m;
  a.voxels_per_side = m.voxels_per_side;
  a.full_map = m.full_map;
  a.blocks.reserve(m.blocks.size());
  for (const auto& mb : m.blocks) {
    a.blocks.push_back(VoxelBlockData{Vec3i(mb.index_x, mb.index_y, mb.index_z), mb.data});
  }
  return a;
}

mmsg::HandoffGraph::Request toMsg(const HandoffRequest& r) {
  mmsg::HandoffGraph::Request m;
  m.id = r.id.value();
  m.graph = toMsg(r.graph);
  m.deployment = toMsg(r.deployment);
  return m;
}

HandoffRequest fromMsg(const mmsg::HandoffGraph::Request& m) {
  return HandoffRequest{HandoffId(m.id), fromMsg(m.graph), fromMsg(m.deployment)};
}

mmsg::HandoffGraph::Response toMsg(const HandoffResponse& r) {
  mmsg::HandoffGraph::Response m;
  m.accepted = r.accepted;
  m.message = r.message;
  m.frontiers_accepted = r.frontiers_accepted;
  return m;
}

HandoffResponse fromMsg(const mmsg::HandoffGraph::Response& m) {
  return HandoffResponse{m.accepted != 0, m.message, m.frontiers_accepted};
}

mmsg::QueryFootprint::Response toMsg(const FootprintStats& s) {
  mmsg::QueryFootprint::Response m;
  m.trav_avg = s.trav_avg;
  m.trav_min = s.trav_min;
  m.unknown_fraction = s.unknown_fraction;
  m.cell_count = s.cell_count;
  return m;
}

FootprintStats fromMsg(const mmsg::QueryFootprint::Response& m) {
  return FootprintStats{m.trav_avg, m.trav_min, m.unknown_fraction, m.cell_count};
}

}  // namespace me
