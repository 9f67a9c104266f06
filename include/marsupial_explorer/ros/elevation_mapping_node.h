// elevation_mapping_node: the ground robot's robot-centric elevation map and geometric
// traversability (paper §III-A). Subscribes `lidar/points` (PointCloud2) and TF
// (map_frame → base_frame → cloud frame); a cloud whose TF does not arrive within
// transform_tolerance_s is dropped and counted. Publishes `traversability_grid`
// (TraversabilityGrid), `traversability_map` (OccupancyGrid, 0-100 = risk, -1 unknown),
// `elevation_cloud` (PointCloud2 coloured by T^g) and `/diagnostics`. Services `query_footprint`,
// `clear_map` (Trigger), `save_map`, `load_map`. Callbacks run on the single ROS spinner thread.
#pragma once

#include "marsupial_explorer/common/scoped_timer.h"
#include "marsupial_explorer/elevation/elevation_params.h"

#include <marsupial_explorer/LoadMap.h>
#include <marsupial_explorer/QueryFootprint.h>
#include <marsupial_explorer/SaveMap.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <deque>
#include <memory>
#include <string>

namespace me {

class ElevationMappingNode {
 public:
  /// The node's own (ROS-side) parameters; the map's are ElevationParams.
  struct Config {
    std::string map_frame = "odom";        //!< frame the map lives in
    std::string base_frame = "base_link";  //!< robot frame the map follows
    double base_to_ground_m = 0.0;         //!< height of base_frame above the ground [m], >= 0
    double transform_tolerance_s = 0.2;    //!< wait for a cloud's TF at most this long [s], >= 0
    int queue_size = 5;                    //!< clouds waiting for TF; the oldest drops [1, 100]
    double publish_rate_hz = 2.0;          //!< traversability_grid / map / cloud rate [Hz], > 0
    double diagnostics_rate_hz = 1.0;      //!< /diagnostics rate [Hz], > 0
    void validate() const;
  };

  ElevationMappingNode(ros::NodeHandle& nh, ros::NodeHandle& nh_private);

 private:
  struct Pending {
    sensor_msgs::PointCloud2::ConstPtr cloud;
    ros::WallTime received;
  };

  void cloudCallback(const sensor_msgs::PointCloud2::ConstPtr& msg);
  void processPending();
  /// False when the TF is not available yet.
  bool tryIntegrate(const sensor_msgs::PointCloud2& cloud);
  void publishMaps();
  void publishDiagnostics();
  bool queryFootprint(::marsupial_explorer::QueryFootprint::Request& req,
                      ::marsupial_explorer::QueryFootprint::Response& res);
  bool clearMap(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool saveMap(::marsupial_explorer::SaveMap::Request& req,
               ::marsupial_explorer::SaveMap::Response& res);
  bool loadMap(::marsupial_explorer::LoadMap::Request& req,
               ::marsupial_explorer::LoadMap::Response& res);

  Config config_;
  ElevationParams params_;
  std::unique_ptr<ElevationMap> map_;
  std::unique_ptr<TerrainRisk> risk_;
  std::unique_ptr<FootprintQuery> footprint_;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Subscriber cloud_sub_;
  ros::Publisher grid_pub_, occupancy_pub_, cloud_pub_, diagnostics_pub_;
  ros::ServiceServer query_srv_, clear_srv_, save_srv_, load_srv_;
  ros::Timer pending_timer_, publish_timer_, diagnostics_timer_;

  std::deque<Pending> pending_;
  ros::Time last_stamp_;
  bool map_changed_ = false;
  IntegrationStats point_stats_;
  std::size_t clouds_received_ = 0;
  std::size_t clouds_integrated_ = 0;
  std::size_t clouds_dropped_tf_ = 0;
  std::size_t clouds_dropped_queue_ = 0;
  std::size_t clouds_malformed_ = 0;
  std::size_t grids_published_ = 0;
  TimingStats update_time_;
};

}  // namespace me
