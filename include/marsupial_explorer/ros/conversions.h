// toMsg / fromMsg between the core types and the package's ROS messages. Exact round trips,
// NaN preserved. fromMsg throws std::invalid_argument on a malformed message (e.g. layer sizes).
#pragma once

#include "marsupial_explorer/common/navigation_graph.h"
#include "marsupial_explorer/common/traversability_grid.h"
#include "marsupial_explorer/common/voxel_block_array.h"

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <marsupial_explorer/CandidatePath.h>
#include <marsupial_explorer/DeploymentZone.h>
#include <marsupial_explorer/GraphEdge.h>
#include <marsupial_explorer/GraphNode.h>
#include <marsupial_explorer/HandoffGraph.h>
#include <marsupial_explorer/NavigationGraph.h>
#include <marsupial_explorer/QueryFootprint.h>
#include <marsupial_explorer/TraversabilityGrid.h>
#include <marsupial_explorer/VoxelBlockArray.h>
#include <std_msgs/Header.h>

namespace me {

namespace mmsg = ::marsupial_explorer;

std_msgs::Header toMsg(const Header& h);
Header fromMsg(const std_msgs::Header& m);

geometry_msgs::Transform toMsg(const Transform& T);
Transform fromMsg(const geometry_msgs::Transform& m);  //!< throws on a zero/non-finite rotation

mmsg::GraphNode toMsg(const GraphNode& n);
GraphNode fromMsg(const mmsg::GraphNode& m);
mmsg::GraphEdge toMsg(const GraphEdge& e);
GraphEdge fromMsg(const mmsg::GraphEdge& m);
mmsg::NavigationGraph toMsg(const NavigationGraph& g);
NavigationGraph fromMsg(const mmsg::NavigationGraph& m);  //!< throws on an unknown level
mmsg::CandidatePath toMsg(const CandidatePath& p);
CandidatePath fromMsg(const mmsg::CandidatePath& m);
mmsg::DeploymentZone toMsg(const DeploymentZone& z);
DeploymentZone fromMsg(const mmsg::DeploymentZone& m);

mmsg::TraversabilityGrid toMsg(const TraversabilityGrid& g);
TraversabilityGrid fromMsg(const mmsg::TraversabilityGrid& m);  //!< throws on size mismatch

mmsg::VoxelBlockArray toMsg(const VoxelBlockArray& a);
VoxelBlockArray fromMsg(const mmsg::VoxelBlockArray& m);

mmsg::HandoffGraph::Request toMsg(const HandoffRequest& r);
HandoffRequest fromMsg(const mmsg::HandoffGraph::Request& m);
mmsg::HandoffGraph::Response toMsg(const HandoffResponse& r);
HandoffResponse fromMsg(const mmsg::HandoffGraph::Response& m);

mmsg::QueryFootprint::Response toMsg(const FootprintStats& s);
FootprintStats fromMsg(const mmsg::QueryFootprint::Response& m);

}  // namespace me
