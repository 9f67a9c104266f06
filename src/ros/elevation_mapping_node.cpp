#include "marsupial_explorer/ros/elevation_mapping_node.h"

#include "marsupial_explorer/elevation/elevation_map_io.h"
#include "marsupial_explorer/ros/cloud_decode.h"
#include "marsupial_explorer/ros/conversions.h"
#include "marsupial_explorer/ros/diagnostics.h"
#include "marsupial_explorer/ros/elevation_conversions.h"
#include "marsupial_explorer/ros/param_reader.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <marsupial_explorer/TraversabilityGrid.h>
#include <nav_msgs/OccupancyGrid.h>
#include <tf2_eigen/tf2_eigen.h>

#include <sstream>

namespace me {

namespace mmsg = ::marsupial_explorer;

void ElevationMappingNode::Config::validate() const {
  checkNotEmpty(map_frame, "map_frame");
  checkNotEmpty(base_frame, "base_frame");
  check(base_to_ground_m, GE, 0.0, "base_to_ground_m");
  check(transform_tolerance_s, GE, 0.0, "transform_tolerance_s");
  checkInRange(queue_size, 1, 100, "queue_size");
  check(publish_rate_hz, GT, 0.0, "publish_rate_hz");
  check(diagnostics_rate_hz, GT, 0.0, "diagnostics_rate_hz");
}

ElevationMappingNode::ElevationMappingNode(ros::NodeHandle& nh, ros::NodeHandle& nh_private)
    : tf_listener_(tf_buffer_) {
  ParamReader params(nh_private);
  params.optional("map_frame", &config_.map_frame)
      .optional("base_frame", &config_.base_frame)
      .optional("base_to_ground_m", &config_.base_to_ground_m)
      .optional("transform_tolerance_s", &config_.transform_tolerance_s)
      .optional("queue_size", &config_.queue_size)
      .optional("publish_rate_hz", &config_.publish_rate_hz)
      .optional("diagnostics_rate_hz", &config_.diagnostics_rate_hz);
  forEachParameter(&params_, [&](const char* name, auto* value) { params.optional(name, value); });
  config_.validate();
  params_.validate();
  params.rejectUnknown();
  map_ = std::make_unique<ElevationMap>(params_.map);
  risk_ = std::make_unique<TerrainRisk>(params_.risk);
  footprint_ = std::make_unique<FootprintQuery>(params_.footprint);

  grid_pub_ = nh.advertise<mmsg::TraversabilityGrid>("traversability_grid", 1, true);
  occupancy_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("traversability_map", 1, true);
  cloud_pub_ = nh.advertise<sensor_msgs::PointCloud2>("elevation_cloud", 1);
  diagnostics_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 5);
  cloud_sub_ = nh.subscribe("lidar/points", static_cast<std::uint32_t>(config_.queue_size),
                            &ElevationMappingNode::cloudCallback, this);
  query_srv_ = nh.advertiseService("query_footprint", &ElevationMappingNode::queryFootprint, this);
  clear_srv_ = nh.advertiseService("clear_map", &ElevationMappingNode::clearMap, this);
  save_srv_ = nh.advertiseService("save_map", &ElevationMappingNode::saveMap, this);
  load_srv_ = nh.advertiseService("load_map", &ElevationMappingNode::loadMap, this);
  pending_timer_ =
      nh.createTimer(ros::Duration(0.02), [this](const ros::TimerEvent&) { processPending(); });
  publish_timer_ = nh.createTimer(ros::Duration(1.0 / config_.publish_rate_hz),
                                  [this](const ros::TimerEvent&) { publishMaps(); });
  diagnostics_timer_ = nh.createTimer(ros::Duration(1.0 / config_.diagnostics_rate_hz),
                                      [this](const ros::TimerEvent&) { publishDiagnostics(); });
  ROS_INFO("elevation map %d x %d cells at %.3f m in '%s', following '%s'", map_->sizeX(),
           map_->sizeY(), map_->resolution(), config_.map_frame.c_str(),
           config_.base_frame.c_str());
}

void ElevationMappingNode::cloudCallback(const sensor_msgs::PointCloud2::ConstPtr& msg) {
  ++clouds_received_;
  pending_.push_back({msg, ros::WallTime::now()});
  while (pending_.size() > static_cast<std::size_t>(config_.queue_size)) {
    pending_.pop_front();
    ++clouds_dropped_queue_;
    ROS_WARN_THROTTLE(5.0, "cloud queue full: dropped the oldest (%zu so far)",
                      clouds_dropped_queue_);
  }
  processPending();
}

void ElevationMappingNode::processPending() {
  const ros::WallDuration tolerance(config_.transform_tolerance_s);
  while (!pending_.empty()) {
    const Pending& p = pending_.front();
    if (!tryIntegrate(*p.cloud)) {
      if (ros::WallTime::now() - p.received < tolerance) return;  // keep waiting, in order
      ++clouds_dropped_tf_;
      ROS_WARN_THROTTLE(5.0, "no TF %s <- %s / %s at %.3f within %.2f s: cloud dropped (%zu)",
                        config_.map_frame.c_str(), p.cloud->header.frame_id.c_str(),
                        config_.base_frame.c_str(), p.cloud->header.stamp.toSec(),
                        config_.transform_tolerance_s, clouds_dropped_tf_);
    }
    pending_.pop_front();
  }
}

bool ElevationMappingNode::tryIntegrate(const sensor_msgs::PointCloud2& cloud) {
  const ros::Time stamp = cloud.header.stamp;
  const std::string& frame = cloud.header.frame_id;
  if (!tf_buffer_.canTransform(config_.map_frame, frame, stamp) ||
      !tf_buffer_.canTransform(config_.map_frame, config_.base_frame, stamp)) {
    return false;
  }
  Transform T_M_S, T_M_B;
  try {
    T_M_S = tf2::transformToEigen(tf_buffer_.lookupTransform(config_.map_frame, frame, stamp));
    T_M_B = tf2::transformToEigen(
        tf_buffer_.lookupTransform(config_.map_frame, config_.base_frame, stamp));
  } catch (const tf2::TransformException& e) {
    return false;
  }
  const DecodedCloud points_S = decodeCloud(cloud);
  if (!points_S.ok()) {
    ++clouds_malformed_;
    ROS_ERROR_THROTTLE(5.0, "malformed cloud dropped (%zu so far): %s", clouds_malformed_,
                       points_S.error.c_str());
    return true;  // handled: never retried
  }
  // The decoder drops non-finite points; they count as received and dropped, as in the map.
  point_stats_.received += points_S.nonfinite;
  point_stats_.nonfinite += points_S.nonfinite;
  {
    ScopedTimer timer(&update_time_);
    map_->moveTo(T_M_B.translation().head<2>());
    point_stats_ +=
        map_->integrate(points_S.points, T_M_S, T_M_B.translation().z() - config_.base_to_ground_m);
    risk_->updateChanged(map_.get());
  }
  ++clouds_integrated_;
  last_stamp_ = stamp;
  map_changed_ = true;
  return true;
}

void ElevationMappingNode::publishMaps() {
  if (!map_changed_) return;
  map_changed_ = false;
  TraversabilityGrid grid;
  map_->toGrid(&grid);
  grid.header.frame_id = config_.map_frame;
  grid.header.stamp_ns = last_stamp_.toNSec();
  grid_pub_.publish(toMsg(grid));
  occupancy_pub_.publish(toOccupancyGrid(grid));
  if (cloud_pub_.getNumSubscribers() > 0) cloud_pub_.publish(toElevationCloud(grid));
  ++grids_published_;
}

void ElevationMappingNode::publishDiagnostics() {
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  diagnostic_msgs::DiagnosticStatus s;
  s.name = ros::this_node::getName() + ": elevation map";
  s.hardware_id = config_.map_frame;
  const std::size_t dropped_clouds = clouds_dropped_tf_ + clouds_dropped_queue_ + clouds_malformed_;
  s.level = dropped_clouds > 0 ? diagnostic_msgs::DiagnosticStatus::WARN
                               : diagnostic_msgs::DiagnosticStatus::OK;
  s.message = dropped_clouds > 0 ? "some clouds dropped" : "ok";
  auto add = [&s](const std::string& key, double v) { addValue(&s, key, v); };
  add("clouds_received", clouds_received_);
  add("clouds_integrated", clouds_integrated_);
  add("clouds_dropped_tf", clouds_dropped_tf_);
  add("clouds_dropped_queue", clouds_dropped_queue_);
  add("clouds_malformed", clouds_malformed_);
  add("points_received", point_stats_.received);
  add("points_fused", point_stats_.fused);
  add("points_dropped_nonfinite", point_stats_.nonfinite);
  add("points_dropped_range", point_stats_.out_of_range);
  add("points_dropped_band", point_stats_.outside_band);
  add("points_dropped_outside_map", point_stats_.outside_map);
  add("points_gated", point_stats_.gated);
  add("update_time_last_ms", 1e3 * update_time_.lastS());
  add("update_time_mean_ms", 1e3 * update_time_.meanS());
  add("update_time_max_ms", 1e3 * update_time_.maxS());
  add("grids_published", grids_published_);
  array.status.push_back(s);
  diagnostics_pub_.publish(array);
}

bool ElevationMappingNode::queryFootprint(mmsg::QueryFootprint::Request& req,
                                          mmsg::QueryFootprint::Response& res) {
  res = toMsg(footprint_->query(map_->view(ElevationMap::kTraversability),
                                Pose2d{req.x, req.y, req.yaw}, req.length_m, req.width_m));
  return true;
}

bool ElevationMappingNode::clearMap(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  map_->clear();
  map_changed_ = true;
  res.success = true;
  res.message = "map cleared";
  return true;
}

// Both services answer every request: an exception (e.g. std::bad_alloc) becomes the reason.
bool ElevationMappingNode::saveMap(mmsg::SaveMap::Request& req, mmsg::SaveMap::Response& res) {
  std::string error;
  try {
    error = saveElevationMap(*map_, req.path);
  } catch (const std::exception& e) {
    error = std::string("saving '") + req.path + "' failed: " + e.what();
  }
  res.success = error.empty();
  res.message = error.empty() ? "saved to " + req.path : error;
  return true;
}

bool ElevationMappingNode::loadMap(mmsg::LoadMap::Request& req, mmsg::LoadMap::Response& res) {
  std::string error;
  try {
    error = loadElevationMap(req.path, map_.get());
  } catch (const std::exception& e) {
    error = std::string("loading '") + req.path + "' failed: " + e.what();
  }
  res.success = error.empty();
  res.message = error.empty() ? "loaded " + req.path : "map unchanged: " + error;
  if (res.success) {
    risk_->updateChanged(map_.get());
    map_changed_ = true;
  }
  return true;
}

}  // namespace me
