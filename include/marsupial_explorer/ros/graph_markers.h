// Renders a NavigationGraph as rviz markers: nodes coloured by confidence, frontiers larger,
// edges as lines. Pure function, thread-safe.
#pragma once

#include "marsupial_explorer/common/colormap.h"
#include "marsupial_explorer/common/navigation_graph.h"
#include "marsupial_explorer/common/types.h"

#include <visualization_msgs/MarkerArray.h>

#include <string>

namespace me {

struct GraphMarkerConfig {
  double node_scale_m = 0.25;      //!< sphere diameter of ordinary nodes [m], > 0
  double frontier_scale_m = 0.6;   //!< sphere diameter of frontier nodes [m], > 0
  double edge_width_m = 0.04;      //!< line width of edges [m], > 0
  double marker_lifetime_s = 0.0;  //!< 0 = until replaced [s], >= 0
  void validate() const;
};

/// A DELETEALL marker followed by node, frontier and edge markers in namespace `<level>/...`.
/// Edges whose ends name no node and nodes with non-finite positions are left out.
visualization_msgs::MarkerArray toMarkers(const NavigationGraph& graph,
                                          const GraphMarkerConfig& config);

/// An upright cylinder (a deployment zone, a keep-out) of `diameter_m` and `height_m` centred at
/// `center`, in `header`'s frame; colour and alpha in [0, 1].
visualization_msgs::Marker cylinderMarker(const std_msgs::Header& header, const std::string& ns,
                                          int id, const Vec3d& center, double diameter_m,
                                          double height_m, const Rgb& color, float alpha);

}  // namespace me
