// graph_handoff_node: the aerial side of the ground-to-aerial handoff (paper §IV-B, DESIGN.md
// §5.5). Services `colocalize` (Colocalize.srv: the ground scan in map_frame against the latest
// aerial scan from `points` → T_map_aerialodom, also broadcast as a static TF) and `handoff_graph`
// (HandoffGraph.srv: validated whole, idempotent by handoff id, transformed into aerial_frame).
// Publishes the accepted graph on `unified_graph` and the deployment zone on `deployment_zone`
// (both latched, for the aerial planner) and one record per handoff call on `handoff_log`
// (marsupial_explorer/HandoffLog), and its counts on `/diagnostics` (scans accepted and dropped,
// handoff and colocalize calls by outcome) every 1 / diagnostics_rate_hz s. Callbacks run on the
// single ROS spinner thread; an aerial scan waits for its TF in a tf2_ros::MessageFilter, so no
// callback ever blocks on TF (a blocking wait on simulated time stalls the services while the
// clock's publisher waits for one of them).
#pragma once

#include "marsupial_explorer/handoff/handoff_registry.h"
#include "marsupial_explorer/handoff/scan_colocalizer.h"

#include <marsupial_explorer/Colocalize.h>
#include <marsupial_explorer/HandoffGraph.h>
#include <message_filters/subscriber.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace me {

class GraphHandoffNode {
 public:
  struct Config {
    std::string map_frame = "map";             //!< the ground robot's world frame (graphs, scans)
    std::string aerial_frame = "aerial/odom";  //!< the aerial planner's frame
    //! [x, y, z, yaw] of T_map_aerialodom [m, rad] to use until co-localization succeeds;
    //! empty = none
    std::vector<double> T_map_aerialodom;
    bool use_tf = false;           //!< without either, look the transform up in TF
    bool publish_tf = true;        //!< broadcast a co-localization result as map → aerial_frame
    double max_scan_age_s = 30.0;  //!< an older aerial scan is not used to co-localize [s]
    int scan_queue_size = 5;       //!< aerial scans held while their TF has not arrived
    int remembered_ids = 1024;     //!< handoff ids whose answer is kept
    double diagnostics_rate_hz = 1.0;  //!< /diagnostics rate [Hz], > 0
    void validate() const;
  };

  GraphHandoffNode(ros::NodeHandle& nh, ros::NodeHandle& nh_private);

 private:
  void scanCallback(const sensor_msgs::PointCloud2::ConstPtr& msg);
  void scanDropped(const sensor_msgs::PointCloud2::ConstPtr& msg,
                   tf2_ros::filter_failure_reasons::FilterFailureReason reason);
  bool colocalize(::marsupial_explorer::Colocalize::Request& req,
                  ::marsupial_explorer::Colocalize::Response& res);
  bool handoffGraph(::marsupial_explorer::HandoffGraph::Request& req,
                    ::marsupial_explorer::HandoffGraph::Response& res);
  std::uint32_t apply(const HandoffRequest& request);
  std::optional<Transform> aerialFromMap(std::string* why) const;
  void log(const ::marsupial_explorer::HandoffGraph::Request& req, const HandoffResponse& response,
           std::uint8_t outcome);
  void publishDiagnostics();

  Config config_;
  std::unique_ptr<ScanColocalizer> colocalizer_;
  std::unique_ptr<HandoffRegistry> registry_;
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  message_filters::Subscriber<sensor_msgs::PointCloud2> scan_sub_;
  std::unique_ptr<tf2_ros::MessageFilter<sensor_msgs::PointCloud2>> scan_filter_;
  std::atomic<std::size_t> scans_dropped_{0};  //!< no TF in time, malformed, or no finite point
  ros::Publisher graph_pub_, zone_pub_, log_pub_, diagnostics_pub_;
  ros::ServiceServer colocalize_srv_, handoff_srv_;
  ros::Timer diagnostics_timer_;

  std::vector<Vec3f> aerial_scan_;  //!< latest scan from `points`, in aerial_frame
  ros::Time aerial_scan_stamp_;
  std::optional<Transform> T_map_aerial_;  //!< co-localization result or the configured prior
  bool colocalized_ = false;
  Transform T_aerial_map_apply_ = Transform::Identity();  //!< used by apply() during a handoff
  std::size_t handoffs_ = 0;
  std::size_t scans_accepted_ = 0;
  std::size_t handoffs_accepted_ = 0, handoffs_refused_ = 0, handoffs_repeated_ = 0;
  std::size_t colocalize_calls_ = 0, colocalize_refused_ = 0, colocalize_failed_ = 0;
};

}  // namespace me
