// graph_planner_node: the hierarchical graph planner (paper §III-C) on a robot, mode ground or
// aerial. Mirrors `traversability_grid` (ground) and `tsdf_blocks`; plans at plan_rate_hz from the
// robot pose in TF (map_frame → base_frame). Publishes `planned_path` (nav_msgs/Path), `way_point`
// (PoseStamped), `graphs` (MarkerArray), `local_graph` / `candidate_graph` (NavigationGraph),
// `candidate_paths` (CandidatePathArray), `deployment_zone` (latched), `status` (std_msgs/String)
// and `/diagnostics` with per-stage timing and drop counters. Ground mode hands the unified graph
// to the aerial robot (HandoffClient) when a deployment zone is declared; aerial mode seeds its
// global graph from `unified_graph`. A robot that does not move along its path for stall/timeout_s
// gets a keep-out there (StallMonitor). Callbacks run on the single ROS spinner thread.
#pragma once

#include "marsupial_explorer/common/scoped_timer.h"
#include "marsupial_explorer/planning/grid_terrain_map.h"
#include "marsupial_explorer/planning/hierarchical_planner.h"
#include "marsupial_explorer/planning/stall_monitor.h"
#include "marsupial_explorer/planning/tsdf_volumetric_map.h"
#include "marsupial_explorer/ros/graph_markers.h"
#include "marsupial_explorer/ros/handoff_client.h"
#include "marsupial_explorer/tsdf/tsdf_mirror.h"

#include <marsupial_explorer/NavigationGraph.h>
#include <marsupial_explorer/TraversabilityGrid.h>
#include <marsupial_explorer/VoxelBlockArray.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <memory>
#include <optional>
#include <string>

namespace me {

class GraphPlannerNode {
 public:
  struct Config {
    std::string map_frame = "map";         //!< frame of the maps, graphs and paths
    std::string base_frame = "base_link";  //!< the robot
    double plan_rate_hz = 2.0;             //!< planning cycles per second, > 0
    double transform_tolerance_s = 0.2;    //!< a robot pose older than this is stale [s], >= 0
    //! the body centre above the base frame's origin [m]: the planner's root is the body centre
    //! (node height) where the terrain under the robot is unknown — e.g. in the LiDAR's blind
    //! ring before the robot has moved — instead of the base frame on the floor
    double body_above_base_m = 0.0;
    double max_grid_age_s = 5.0;  //!< ground: a traversability grid older than this is stale [s]
    double waypoint_lookahead_m = 2.0;  //!< way_point: this far along the planned path [m], > 0
    bool handoff_enabled = true;        //!< ground: call the aerial robot on a deployment zone
    //! ground: hand off once the robot is this close to the zone (horizontally) [m], > 0: the
    //! drone rides to the zone and takes off there
    double handoff_distance_m = 1.5;
    double diagnostics_rate_hz = 1.0;  //!< [Hz], > 0
    void validate() const;
  };

  GraphPlannerNode(ros::NodeHandle& nh, ros::NodeHandle& nh_private);

 private:
  void gridCallback(const ::marsupial_explorer::TraversabilityGrid::ConstPtr& msg);
  void blocksCallback(const ::marsupial_explorer::VoxelBlockArray::ConstPtr& msg);
  void warnOfDroppedValues();  //!< once per change of the mirror's drop counts (throttled)
  void unifiedGraphCallback(const ::marsupial_explorer::NavigationGraph::ConstPtr& msg);
  void planCycle();
  std::optional<PlanarPose> robotPose(const ros::Time& now);
  /// Publishes a cycle's results; returns the path the robot is sent along (empty: stand).
  std::vector<Vec3d> publish(const PlanResult& result, const ros::Time& stamp);
  void checkStall(const PlanResult& result, const PlanarPose& robot, const std::vector<Vec3d>& path,
                  const ros::Time& now);
  void publishPath(const std::vector<Vec3d>& path, const ros::Time& stamp);
  void maybeHandoff(const PlanResult& result, const PlanarPose& robot, const ros::Time& stamp);
  void publishDiagnostics();

  Config config_;
  PlannerMode mode_ = PlannerMode::kGround;
  std::unique_ptr<HierarchicalPlanner> planner_;
  std::unique_ptr<TsdfMirror> mirror_;
  std::unique_ptr<TsdfVolumetricMap> volume_;
  std::unique_ptr<GridTerrainMap> terrain_;
  std::unique_ptr<HandoffClient> handoff_;
  std::unique_ptr<StallMonitor> stall_;
  GraphMarkerConfig marker_config_;
  ros::Time grid_stamp_;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Subscriber grid_sub_, blocks_sub_, unified_sub_;
  ros::Publisher path_pub_, waypoint_pub_, markers_pub_, local_pub_, candidate_pub_, paths_pub_,
      zone_pub_, status_pub_, diagnostics_pub_;
  ros::Timer plan_timer_, diagnostics_timer_;

  std::string status_ = "waiting";

  std::string logged_status_;  //!< the status (and approach) last logged, to log changes only

  bool logged_approach_ = false;
  std::optional<ZoneId> handed_off_zone_;
  std::uint64_t next_handoff_id_ = 1;
  std::size_t cycles_ = 0, skipped_no_pose_ = 0, skipped_no_terrain_ = 0, skipped_stale_grid_ = 0,
              skipped_no_map_ = 0, grids_dropped_ = 0, block_updates_ = 0,
              block_updates_dropped_ = 0, unified_graphs_ = 0;
  std::uint64_t values_dropped_warned_ = 0;  //!< the mirror's drop count at the last warning
  TimingStats cycle_time_;
  PlannerTiming last_timing_;
};

}  // namespace me
