// trav_tsdf_node (paper §III-B, DESIGN.md §5.3): the traversability-augmented TSDF. Subscribes
// `points_traversability` (x y z traversability, e.g. from semantic_fusion_node) or, with
// use_traversability: false, `lidar/points` (x y z), and TF (world_frame ← sensor frame at the
// cloud's stamp); a cloud without TF within tf_timeout_s, or malformed, is dropped and counted.
// Publishes `tsdf_blocks` (VoxelBlockArray of the blocks changed since the last publish; the full
// map to each new subscriber and after a load or clear), `occupied_voxels` (PointCloud2 x y z
// traversability), `mesh` (Marker triangle list coloured by T^s) and `/diagnostics`. Services
// `save_map`, `load_map` (SaveMap / LoadMap), `clear_map` (Trigger), `export_octomap` (SaveMap,
// path of the .bt). With autosave_period_s > 0 the map is saved atomically to autosave_path while
// it changes and reloaded from there at start, so a respawned node resumes the map it had.
// Callbacks run on the single ROS spinner thread.
#pragma once

#include "marsupial_explorer/common/scoped_timer.h"
#include "marsupial_explorer/tsdf/layer.h"
#include "marsupial_explorer/tsdf/range_image.h"
#include "marsupial_explorer/tsdf/tsdf_integrator.h"
#include "marsupial_explorer/tsdf/unknown_clearing.h"

#include <marsupial_explorer/LoadMap.h>
#include <marsupial_explorer/SaveMap.h>
#include <marsupial_explorer/VoxelBlockArray.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/Marker.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace me {

/// The finite points of a cloud (and their traversability) in the cloud's frame.
struct TsdfInputCloud {
  std::vector<Vec3f> points;
  std::vector<float> traversability;  //!< one per point, or empty when not read
  int rows = 1, cols = 0;             //!< organised layout (rows > 1) or one row
  std::size_t nonfinite = 0;          //!< points dropped for a NaN / inf x, y or z
};
/// The cloud through decodeCloud() (ros/cloud_decode.h), traversability required when
/// `read_traversability`. Throws std::invalid_argument with the decoder's reason.
TsdfInputCloud tsdfCloudFromMsg(const sensor_msgs::PointCloud2& msg, bool read_traversability);

class TravTsdfNode {
 public:
  struct Config {
    std::string world_frame = "map";  //!< frame the map lives in
    std::string sensor_frame;         //!< ray origin frame; empty: the cloud's own frame
    bool use_traversability = true;   //!< subscribe points_traversability, else lidar/points
    double tf_timeout_s = 0.2;        //!< wait for a cloud's TF at most this long [s], >= 0
    int image_rows = 64;    //!< range image rows for unorganised clouds (organised: cloud height)
    int image_cols = 1024;  //!< range image columns for unorganised clouds (organised: width)
    double publish_rate_hz = 2.0;      //!< tsdf_blocks / occupied_voxels rate [Hz], > 0
    double mesh_rate_hz = 0.2;         //!< mesh rate [Hz], > 0
    double diagnostics_rate_hz = 1.0;  //!< /diagnostics rate [Hz], > 0
    Layer::Config layer;
    TsdfIntegratorConfig integrator;
    RangeImage::Config range_image;
    //! never-observed voxels around the robot set free after each scan (off when radius 0)
    UnknownClearingConfig clear_unknown;
    std::string base_frame;  //!< the robot's base frame, needed when clear_unknown is on
    //! the map is saved atomically to autosave_path every this many wall seconds when it changed
    //! (0: off), and reloaded from there when the node starts (e.g. respawned after a crash)
    double autosave_period_s = 0.0;
    std::string autosave_path;  //!< needed when autosave_period_s > 0
    void validate() const;
  };

  TravTsdfNode(ros::NodeHandle& nh, ros::NodeHandle& nh_private);

 private:
  void cloudCallback(const sensor_msgs::PointCloud2::ConstPtr& msg);
  std::optional<Transform> lookup(const std::string& frame, const ros::Time& stamp);
  void drop(const std::string& reason, const std::string& detail);
  void publishUpdates();
  void publishMesh();
  void publishDiagnostics();
  void onBlocksSubscriber(const ros::SingleSubscriberPublisher& pub);
  void restoreAutosave();
  void autosave();
  ::marsupial_explorer::VoxelBlockArray blocksMsg(bool full_map, bool clear_changed);
  bool saveMap(::marsupial_explorer::SaveMap::Request& req,
               ::marsupial_explorer::SaveMap::Response& res);
  bool loadMap(::marsupial_explorer::LoadMap::Request& req,
               ::marsupial_explorer::LoadMap::Response& res);
  bool clearMap(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool exportOctomap(::marsupial_explorer::SaveMap::Request& req,
                     ::marsupial_explorer::SaveMap::Response& res);

  Config config_;
  std::unique_ptr<Layer> layer_;
  std::unique_ptr<TsdfIntegrator> integrator_;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Subscriber cloud_sub_;
  ros::Publisher blocks_pub_, occupied_pub_, mesh_pub_, diagnostics_pub_;
  ros::ServiceServer save_srv_, load_srv_, clear_srv_, export_srv_;
  ros::Timer publish_timer_, mesh_timer_, diagnostics_timer_;
  ros::WallTimer autosave_timer_;

  ros::Time last_stamp_;
  bool full_map_pending_ = false;  //!< the next tsdf_blocks replaces the receivers' maps
  bool occupied_changed_ = false, mesh_changed_ = false;
  std::size_t clouds_ = 0, integrated_ = 0, points_ = 0, block_msgs_ = 0, voxels_cleared_ = 0;
  std::size_t points_nonfinite_ = 0;  //!< dropped by the decoder for a NaN / inf x, y, z
  bool autosave_pending_ = false;     //!< the map changed since the last autosave
  std::size_t autosaves_ = 0, autosave_failures_ = 0, restored_blocks_ = 0;
  TsdfIntegrationStats last_stats_;
  TimingStats integrate_time_;
  static constexpr double kErrorPeriodS = 5.0;  //!< one error line per cause per period
  std::map<std::string, std::size_t> dropped_;  //!< reason → count
  std::map<std::string, ros::WallTime> last_error_;
};

}  // namespace me
