#include "marsupial_explorer/ros/graph_markers.h"

#include "marsupial_explorer/common/colormap.h"
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/ros/conversions.h"

#include <cctype>
#include <unordered_map>

namespace me {

void GraphMarkerConfig::validate() const {
  check(node_scale_m, GT, 0.0, "node_scale_m");
  check(frontier_scale_m, GT, 0.0, "frontier_scale_m");
  check(edge_width_m, GT, 0.0, "edge_width_m");
  check(marker_lifetime_s, GE, 0.0, "marker_lifetime_s");
}

namespace {
std_msgs::ColorRGBA color(const Rgb& c, float a = 1.0f) {
  std_msgs::ColorRGBA m;
  m.r = c.r;
  m.g = c.g;
  m.b = c.b;
  m.a = a;
  return m;
}
geometry_msgs::Point point(const Vec3d& p) {
  geometry_msgs::Point m;
  m.x = p.x();
  m.y = p.y();
  m.z = p.z();
  return m;
}
std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
}  // namespace

visualization_msgs::MarkerArray toMarkers(const NavigationGraph& graph,
                                          const GraphMarkerConfig& config) {
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker clear;
  clear.header = toMsg(graph.header);
  clear.action = visualization_msgs::Marker::DELETEALL;
  array.markers.push_back(clear);

  const std::string ns = lower(graphLevelName(graph.level));
  auto make = [&](const std::string& name, int type, double scale) {
    visualization_msgs::Marker m;
    m.header = toMsg(graph.header);
    m.ns = ns + "/" + name;
    m.id = 0;
    m.type = type;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.scale.x = m.scale.y = m.scale.z = scale;
    m.lifetime = ros::Duration(config.marker_lifetime_s);
    return m;
  };
  auto nodes = make("nodes", visualization_msgs::Marker::SPHERE_LIST, config.node_scale_m);
  auto frontiers =
      make("frontiers", visualization_msgs::Marker::SPHERE_LIST, config.frontier_scale_m);
  auto edges = make("edges", visualization_msgs::Marker::LINE_LIST, config.edge_width_m);
  edges.color = color({0.6f, 0.6f, 0.9f}, 0.8f);

  std::unordered_map<NodeId, Vec3d> positions;
  positions.reserve(graph.nodes.size());
  for (const auto& n : graph.nodes) {
    if (!n.position.allFinite()) continue;
    positions.emplace(n.id, n.position);
    auto& target = n.is_frontier ? frontiers : nodes;
    target.points.push_back(point(n.position));
    target.colors.push_back(color(traversabilityColor(n.confidence)));
  }
  for (const auto& e : graph.edges) {
    const auto a = positions.find(e.from);
    const auto b = positions.find(e.to);
    if (a == positions.end() || b == positions.end()) continue;
    edges.points.push_back(point(a->second));
    edges.points.push_back(point(b->second));
  }
  for (auto* m : {&nodes, &frontiers, &edges}) {
    if (!m->points.empty()) array.markers.push_back(*m);
  }
  return array;
}

visualization_msgs::Marker cylinderMarker(const std_msgs::Header& header, const std::string& ns,
                                          int id, const Vec3d& center, double diameter_m,
                                          double height_m, const Rgb& c, float alpha) {
  visualization_msgs::Marker m;
  m.header = header;
  m.ns = ns;
  m.id = id;
  m.type = visualization_msgs::Marker::CYLINDER;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.position = point(center);
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = diameter_m;
  m.scale.z = height_m;
  m.color = color(c, alpha);
  return m;
}

}  // namespace me
