// semantic_fusion_node (paper §III-B, DESIGN.md §5.2): colour (or a label image), aligned depth
// and camera_info (approximate sync) → per-pixel T^s; each `lidar/points` cloud is paired with the
// newest image set within `max_image_age_s`, projected with TF at both stamps, and published as
// `points_traversability` (x y z intensity traversability label, in `world_frame`). Also publishes
// `traversability_image` (rgb8) and `/diagnostics`. Bad input is refused with a throttled error
// naming the cause. Callbacks run on the single ROS spinner thread.
#pragma once

#include "marsupial_explorer/common/scoped_timer.h"
#include "marsupial_explorer/semantics/semantic_fusion.h"
#include "marsupial_explorer/semantics/terrain_segmenter.h"

#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <map>
#include <memory>
#include <optional>
#include <string>

namespace me {

class SemanticFusionNode {
 public:
  struct Config {
    std::string segmenter = "label_image";  //!< "onnx" or "label_image"
    std::string segmenter_config;           //!< ONNX segmenter YAML (segmenter = onnx)
    std::string label_map;                  //!< label map YAML (segmenter = label_image)
    std::string world_frame = "map";        //!< output frame
    double max_image_age_s = 0.5;           //!< max |t_cloud − t_image| for a pair [s], > 0
    double depth_scale_m = 0.001;           //!< metres per unit of a 16UC1 depth image, > 0
    double tf_timeout_s = 0.1;              //!< wait for TF at a stamp [s], >= 0
    int sync_queue_size = 10;               //!< approximate-sync queue, >= 1
    double diagnostics_period_s = 1.0;      //!< [s], > 0
    SemanticFusion::Config fusion;
    void validate() const;
  };

  SemanticFusionNode(ros::NodeHandle& nh, ros::NodeHandle& nh_private);

 private:
  using SyncPolicy =
      message_filters::sync_policies::ApproximateTime<sensor_msgs::Image, sensor_msgs::Image,
                                                      sensor_msgs::CameraInfo>;

  void imageCallback(const sensor_msgs::Image::ConstPtr& image,
                     const sensor_msgs::Image::ConstPtr& depth,
                     const sensor_msgs::CameraInfo::ConstPtr& info);
  void cloudCallback(const sensor_msgs::PointCloud2::ConstPtr& cloud);
  void publishDiagnostics(const ros::TimerEvent&);
  /// T_world_frame at `stamp`, or nullopt after a throttled error naming the frames.
  std::optional<Transform> lookup(const std::string& frame, const ros::Time& stamp);
  void drop(const std::string& reason, const std::string& detail);

  /// The newest processed image set.
  struct Frame {
    ros::Time stamp;
    std::unique_ptr<CameraModel> camera;
    SemanticFrame semantic;
    Transform T_W_C = Transform::Identity();
  };

  Config config_;
  std::unique_ptr<TerrainSegmenter> segmenter_;
  std::unique_ptr<SemanticFusion> fusion_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  message_filters::Subscriber<sensor_msgs::Image> image_sub_, depth_sub_;
  message_filters::Subscriber<sensor_msgs::CameraInfo> info_sub_;
  std::unique_ptr<message_filters::Synchronizer<SyncPolicy>> sync_;
  ros::Subscriber cloud_sub_;
  ros::Publisher cloud_pub_, image_pub_, diag_pub_;
  ros::Timer diag_timer_;
  std::optional<Frame> frame_;
  TimingStats image_timing_, cloud_timing_;
  static constexpr double kErrorPeriodS = 5.0;  //!< one error line per cause per period
  std::map<std::string, std::size_t> dropped_;  //!< reason → count
  std::map<std::string, ros::WallTime> last_error_;
  std::size_t images_ = 0, clouds_ = 0;
  std::size_t points_nonfinite_ = 0;  //!< points dropped by the decoder for a NaN / inf x, y, z
  double last_fraction_ = 0.0;
  double last_latency_s_ = 0.0;  //!< wall time − cloud stamp when published
};

}  // namespace me
