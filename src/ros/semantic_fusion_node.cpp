#include "marsupial_explorer/ros/semantic_fusion_node.h"

#include "marsupial_explorer/ros/param_reader.h"
#include "marsupial_explorer/ros/semantic_conversions.h"
#include "marsupial_explorer/semantics/label_image_segmenter.h"
#include "marsupial_explorer/semantics/onnx_segmenter.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <tf2_eigen/tf2_eigen.h>

#include <cmath>
#include <sstream>

namespace me {

void SemanticFusionNode::Config::validate() const {
  checkOneOf(segmenter, {"onnx", "label_image"}, "segmenter");
  if (segmenter == "onnx") checkNotEmpty(segmenter_config, "segmenter_config");
  if (segmenter == "label_image") checkNotEmpty(label_map, "label_map");
  checkNotEmpty(world_frame, "world_frame");
  check(max_image_age_s, GT, 0.0, "max_image_age_s");
  check(depth_scale_m, GT, 0.0, "depth_scale_m");
  check(tf_timeout_s, GE, 0.0, "tf_timeout_s");
  check(sync_queue_size, GE, 1, "sync_queue_size");
  check(diagnostics_period_s, GT, 0.0, "diagnostics_period_s");
  fusion.validate();
}

namespace {

SemanticFusionNode::Config readConfig(ParamReader& p) {
  SemanticFusionNode::Config c;
  auto& n = c.fusion.normals;
  auto& d = c.fusion.decay;
  auto& j = c.fusion.projector;
  p.optional("segmenter", &c.segmenter)
      .optional("segmenter_config", &c.segmenter_config)
      .optional("label_map", &c.label_map)
      .optional("world_frame", &c.world_frame)
      .optional("max_image_age_s", &c.max_image_age_s)
      .optional("depth_scale_m", &c.depth_scale_m)
      .optional("tf_timeout_s", &c.tf_timeout_s)
      .optional("sync_queue_size", &c.sync_queue_size)
      .optional("diagnostics_period_s", &c.diagnostics_period_s)
      .optional("min_confidence", &c.fusion.min_confidence)
      .optional("normals/smoothing_radius_px", &n.smoothing_radius_px)
      .optional("normals/difference_radius_px", &n.difference_radius_px)
      .optional("normals/min_valid_fraction", &n.min_valid_fraction)
      .optional("normals/min_depth_m", &n.min_depth_m)
      .optional("normals/max_depth_m", &n.max_depth_m)
      .optional("normals/max_depth_jump_rel", &n.max_depth_jump_rel)
      .optional("alpha/untraversable", &d.alpha_untraversable)
      .optional("alpha/undesirable", &d.alpha_undesirable)
      .optional("alpha/rough", &d.alpha_rough)
      .optional("alpha/optimal", &d.alpha_optimal)
      .optional("projection/min_range_m", &j.min_range_m)
      .optional("projection/occlusion_tolerance_m", &j.occlusion_tolerance_m)
      .optional("projection/occlusion_tolerance_rel", &j.occlusion_tolerance_rel)
      .optional("projection/occlusion_without_depth", &j.occlusion_without_depth);
  c.validate();
  return c;
}

std::unique_ptr<TerrainSegmenter> makeSegmenter(const SemanticFusionNode::Config& c) {
  if (c.segmenter == "onnx") {
    return std::make_unique<OnnxSegmenter>(OnnxSegmenter::loadConfig(c.segmenter_config));
  }
  return std::make_unique<LabelImageSegmenter>(LabelImageSegmenter::loadConfig(c.label_map));
}

}  // namespace

SemanticFusionNode::SemanticFusionNode(ros::NodeHandle& nh, ros::NodeHandle& nh_private)
    : tf_listener_(tf_buffer_) {
  ParamReader params(nh_private);
  config_ = readConfig(params);
  params.rejectUnknown();
  segmenter_ = makeSegmenter(config_);
  fusion_ = std::make_unique<SemanticFusion>(config_.fusion);

  const std::string image_topic =
      config_.segmenter == "onnx" ? "color/image_raw" : "labels/image_raw";
  image_sub_.subscribe(nh, image_topic, 5);
  depth_sub_.subscribe(nh, "depth/image_raw", 5);
  info_sub_.subscribe(nh, "color/camera_info", 5);
  sync_ = std::make_unique<message_filters::Synchronizer<SyncPolicy>>(
      SyncPolicy(config_.sync_queue_size), image_sub_, depth_sub_, info_sub_);
  sync_->registerCallback(&SemanticFusionNode::imageCallback, this);
  cloud_sub_ = nh.subscribe("lidar/points", 5, &SemanticFusionNode::cloudCallback, this);
  cloud_pub_ = nh.advertise<sensor_msgs::PointCloud2>("points_traversability", 5);
  image_pub_ = nh.advertise<sensor_msgs::Image>("traversability_image", 2);
  diag_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 5);
  diag_timer_ = nh.createTimer(ros::Duration(config_.diagnostics_period_s),
                               &SemanticFusionNode::publishDiagnostics, this);
  ROS_INFO("semantic_fusion: segmenter %s on '%s', output in '%s'", config_.segmenter.c_str(),
           image_sub_.getTopic().c_str(), config_.world_frame.c_str());
}

void SemanticFusionNode::drop(const std::string& reason, const std::string& detail) {
  const std::size_t count = ++dropped_[reason];
  // Throttled per cause, so that one recurring fault does not hide another.
  const ros::WallTime now = ros::WallTime::now();
  auto it = last_error_.find(reason);
  if (it != last_error_.end() && (now - it->second).toSec() < kErrorPeriodS) return;
  last_error_[reason] = now;
  ROS_ERROR("semantic_fusion: dropped (%s, %zu so far): %s", reason.c_str(), count, detail.c_str());
}

std::optional<Transform> SemanticFusionNode::lookup(const std::string& frame,
                                                    const ros::Time& stamp) {
  try {
    const auto tf = tf_buffer_.lookupTransform(config_.world_frame, frame, stamp,
                                               ros::Duration(config_.tf_timeout_s));
    return tf2::transformToEigen(tf);
  } catch (const tf2::TransformException& e) {
    drop("missing TF", "no transform " + config_.world_frame + " <- '" + frame + "' at " +
                           std::to_string(stamp.toSec()) + ": " + e.what());
    return std::nullopt;
  }
}

void SemanticFusionNode::imageCallback(const sensor_msgs::Image::ConstPtr& image,
                                       const sensor_msgs::Image::ConstPtr& depth,
                                       const sensor_msgs::CameraInfo::ConstPtr& info) {
  ++images_;
  ScopedTimer timer(&image_timing_);
  Frame f;
  cv::Mat input, depth_m;
  try {
    f.camera = std::make_unique<CameraModel>(cameraConfigFromMsg(*info));
    if (image->width != info->width || image->height != info->height) {
      throw std::invalid_argument("image is " + std::to_string(image->width) + "x" +
                                  std::to_string(image->height) + " but camera_info says " +
                                  std::to_string(info->width) + "x" + std::to_string(info->height));
    }
    if (depth->width != image->width || depth->height != image->height) {
      throw std::invalid_argument("size mismatch: colour " + std::to_string(image->width) + "x" +
                                  std::to_string(image->height) + ", aligned depth " +
                                  std::to_string(depth->width) + "x" +
                                  std::to_string(depth->height));
    }
    input = config_.segmenter == "onnx" ? rgbFromMsg(*image) : labelIdsFromMsg(*image);
    depth_m = depthFromMsg(*depth, config_.depth_scale_m);
  } catch (const std::exception& e) {
    drop("bad image set", e.what());
    return;
  }
  const auto T_W_C =
      lookup(info->header.frame_id.empty() ? image->header.frame_id : info->header.frame_id,
             image->header.stamp);
  if (!T_W_C) return;
  f.T_W_C = *T_W_C;
  f.stamp = image->header.stamp;
  const Vec3d up_C = f.T_W_C.linear().transpose() * Vec3d::UnitZ();  // against gravity
  try {
    const Segmentation seg = segmenter_->segment(input);
    f.semantic = fusion_->makeFrame(seg, depth_m, *f.camera, up_C);  // paper eq. 2 per pixel
  } catch (const std::exception& e) {
    drop("segmentation failed", e.what());
    return;
  }
  if (image_pub_.getNumSubscribers() > 0) {
    const cv::Mat rgb = colorizeTraversability(f.semantic.traversability);
    sensor_msgs::Image out;
    out.header = image->header;
    out.height = rgb.rows;
    out.width = rgb.cols;
    out.encoding = "rgb8";
    out.step = rgb.cols * 3;
    out.data.assign(rgb.data, rgb.data + rgb.total() * 3);
    image_pub_.publish(out);
  }
  frame_ = std::move(f);
}

void SemanticFusionNode::cloudCallback(const sensor_msgs::PointCloud2::ConstPtr& cloud) {
  ++clouds_;
  ScopedTimer timer(&cloud_timing_);
  if (!frame_) {
    ++dropped_["no image yet"];
    ROS_WARN_THROTTLE(5.0, "semantic_fusion: cloud dropped, no image set received yet");
    return;
  }
  const double age_s = std::abs((cloud->header.stamp - frame_->stamp).toSec());
  if (age_s > config_.max_image_age_s) {
    ++dropped_["image too old"];
    ROS_WARN_THROTTLE(5.0, "semantic_fusion: cloud dropped, newest image is %.3f s away (max %.3f)",
                      age_s, config_.max_image_age_s);
    return;
  }
  std::vector<PointXyzi> points_L;
  try {
    std::size_t nonfinite = 0;
    points_L = lidarPointsFromMsg(*cloud, &nonfinite);
    points_nonfinite_ += nonfinite;
  } catch (const std::exception& e) {
    drop("bad cloud", e.what());
    return;
  }
  const auto T_W_L = lookup(cloud->header.frame_id, cloud->header.stamp);
  if (!T_W_L) return;
  const Transform T_C_L = frame_->T_W_C.inverse() * *T_W_L;  // LiDAR at t_cloud → camera at t_img
  std::vector<SemanticPoint> out;
  SemanticProjector projector(config_.fusion.projector);
  const ProjectionStats stats =
      projector.project(points_L, T_C_L, *T_W_L, *frame_->camera, frame_->semantic, &out);
  last_fraction_ = stats.labelledFraction();
  std_msgs::Header header = cloud->header;
  header.frame_id = config_.world_frame;
  cloud_pub_.publish(toMsg(out, header));
  last_latency_s_ = (ros::Time::now() - cloud->header.stamp).toSec();
  ROS_DEBUG("semantic_fusion: %zu points, %zu in image, %zu occluded, %zu labelled", stats.points,
            stats.in_image, stats.occluded, stats.labelled);
}

void SemanticFusionNode::publishDiagnostics(const ros::TimerEvent&) {
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  diagnostic_msgs::DiagnosticStatus s;
  s.name = ros::this_node::getName() + ": semantic fusion";
  s.hardware_id = config_.world_frame;
  std::size_t dropped = 0;
  for (const auto& [reason, count] : dropped_) dropped += count;
  s.level = dropped_.count("bad image set") || dropped_.count("missing TF") ||
                    dropped_.count("bad cloud") || dropped_.count("segmentation failed")
                ? diagnostic_msgs::DiagnosticStatus::WARN
                : diagnostic_msgs::DiagnosticStatus::OK;
  s.message = std::to_string(clouds_) + " clouds, " + std::to_string(dropped) + " dropped";
  auto kv = [&](const std::string& k, const std::string& v) {
    diagnostic_msgs::KeyValue e;
    e.key = k;
    e.value = v;
    s.values.push_back(e);
  };
  kv("image sets", std::to_string(images_));
  kv("clouds", std::to_string(clouds_));
  kv("dropped", std::to_string(dropped));
  for (const auto& [reason, count] : dropped_) kv("dropped: " + reason, std::to_string(count));
  kv("points dropped: non-finite", std::to_string(points_nonfinite_));
  kv("fraction with semantics", std::to_string(last_fraction_));
  kv("image processing mean [ms]", std::to_string(image_timing_.meanS() * 1e3));
  kv("cloud processing mean [ms]", std::to_string(cloud_timing_.meanS() * 1e3));
  kv("latency [ms]", std::to_string(last_latency_s_ * 1e3));
  array.status.push_back(s);
  diag_pub_.publish(array);
}

}  // namespace me
