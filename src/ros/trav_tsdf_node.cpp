#include "marsupial_explorer/ros/trav_tsdf_node.h"

#include "marsupial_explorer/common/colormap.h"
#include "marsupial_explorer/ros/cloud_decode.h"
#include "marsupial_explorer/ros/conversions.h"
#include "marsupial_explorer/ros/diagnostics.h"
#include "marsupial_explorer/ros/param_reader.h"
#include "marsupial_explorer/tsdf/map_io.h"
#include "marsupial_explorer/tsdf/tsdf_mesh.h"
#include "marsupial_explorer/tsdf/tsdf_mirror.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <tf2_eigen/tf2_eigen.h>

#include <unistd.h>

#include <cstring>
#include <sstream>

namespace me {

namespace mmsg = ::marsupial_explorer;

namespace {

TravTsdfNode::Config readConfig(ParamReader& p) {
  TravTsdfNode::Config c;
  auto& i = c.integrator;
  auto& r = c.range_image;
  p.optional("world_frame", &c.world_frame)
      .optional("sensor_frame", &c.sensor_frame)
      .optional("use_traversability", &c.use_traversability)
      .optional("tf_timeout_s", &c.tf_timeout_s)
      .optional("image_rows", &c.image_rows)
      .optional("image_cols", &c.image_cols)
      .optional("publish_rate_hz", &c.publish_rate_hz)
      .optional("mesh_rate_hz", &c.mesh_rate_hz)
      .optional("diagnostics_rate_hz", &c.diagnostics_rate_hz)
      .optional("voxel_size_m", &c.layer.voxel_size_m)
      .optional("voxels_per_side", &c.layer.voxels_per_side)
      .optional("method", &i.method)
      .optional("truncation_distance_m", &i.truncation_distance_m)
      .optional("max_weight", &i.max_weight)
      .optional("distance_weighting", &i.distance_weighting)
      .optional("behind_surface_dropoff", &i.behind_surface_dropoff)
      .optional("incidence_correction", &i.incidence_correction)
      .optional("traversability_band_voxels", &i.traversability_band_voxels)
      .optional("group_rays", &i.group_rays)
      .optional("state/min_weight", &i.state.min_weight)
      .optional("state/occupied_distance_voxels", &i.state.occupied_distance_voxels)
      .optional("max_range_m", &r.max_range_m)
      .optional("min_range_m", &r.min_range_m)
      .optional("allow_clearing", &r.allow_clearing)
      .optional("clearing_range_m", &r.clearing_range_m)
      .optional("max_normal_jump_m", &r.max_normal_jump_m)
      .optional("fill_empty_pixels", &r.fill_empty_pixels)
      .optional("fill_margin_m", &r.fill_margin_m)
      .optional("min_incidence_cos", &r.min_incidence_cos)
      .optional("clear_unknown/radius_m", &c.clear_unknown.radius_m)
      .optional("clear_unknown/z_min_m", &c.clear_unknown.z_min_m)
      .optional("clear_unknown/z_max_m", &c.clear_unknown.z_max_m)
      .optional("base_frame", &c.base_frame)
      .optional("autosave_period_s", &c.autosave_period_s)
      .optional("autosave_path", &c.autosave_path);
  c.validate();
  return c;
}

}  // namespace

TsdfInputCloud tsdfCloudFromMsg(const sensor_msgs::PointCloud2& msg, bool read_traversability) {
  DecodedCloud c = decodeCloud(msg, {{"traversability", read_traversability}});
  if (!c.ok()) throw std::invalid_argument(c.error);
  TsdfInputCloud out;
  out.rows = static_cast<int>(c.rows);
  out.cols = static_cast<int>(c.cols);
  out.points = std::move(c.points);
  if (read_traversability) out.traversability = std::move(c.extra[0]);
  out.nonfinite = c.nonfinite;
  return out;
}

void TravTsdfNode::Config::validate() const {
  checkNotEmpty(world_frame, "world_frame");
  check(tf_timeout_s, GE, 0.0, "tf_timeout_s");
  check(image_rows, GT, 0, "image_rows");
  check(image_cols, GT, 0, "image_cols");
  check(publish_rate_hz, GT, 0.0, "publish_rate_hz");
  check(mesh_rate_hz, GT, 0.0, "mesh_rate_hz");
  check(diagnostics_rate_hz, GT, 0.0, "diagnostics_rate_hz");
  layer.validate();
  integrator.validate();
  range_image.validate();
  clear_unknown.validate();
  if (clear_unknown.enabled()) checkNotEmpty(base_frame, "base_frame (clear_unknown/radius_m > 0)");
  check(autosave_period_s, GE, 0.0, "autosave_period_s");
  if (autosave_period_s > 0.0)
    checkNotEmpty(autosave_path, "autosave_path (autosave_period_s > 0)");
}

TravTsdfNode::TravTsdfNode(ros::NodeHandle& nh, ros::NodeHandle& nh_private)
    : tf_listener_(tf_buffer_) {
  ParamReader params(nh_private);
  config_ = readConfig(params);
  params.rejectUnknown();
  layer_ = std::make_unique<Layer>(config_.layer);
  integrator_ = makeTsdfIntegrator(config_.integrator, layer_.get());
  restoreAutosave();

  blocks_pub_ = nh.advertise<mmsg::VoxelBlockArray>(
      "tsdf_blocks", 5, [this](const ros::SingleSubscriberPublisher& p) { onBlocksSubscriber(p); },
      ros::SubscriberStatusCallback());
  occupied_pub_ = nh.advertise<sensor_msgs::PointCloud2>("occupied_voxels", 1, true);
  mesh_pub_ = nh.advertise<visualization_msgs::Marker>("mesh", 1, true);
  diagnostics_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 5);
  cloud_sub_ = nh.subscribe(config_.use_traversability ? "points_traversability" : "lidar/points",
                            5, &TravTsdfNode::cloudCallback, this);
  save_srv_ = nh.advertiseService("save_map", &TravTsdfNode::saveMap, this);
  load_srv_ = nh.advertiseService("load_map", &TravTsdfNode::loadMap, this);
  clear_srv_ = nh.advertiseService("clear_map", &TravTsdfNode::clearMap, this);
  export_srv_ = nh.advertiseService("export_octomap", &TravTsdfNode::exportOctomap, this);
  publish_timer_ = nh.createTimer(ros::Duration(1.0 / config_.publish_rate_hz),
                                  [this](const ros::TimerEvent&) { publishUpdates(); });
  mesh_timer_ = nh.createTimer(ros::Duration(1.0 / config_.mesh_rate_hz),
                               [this](const ros::TimerEvent&) { publishMesh(); });
  diagnostics_timer_ = nh.createTimer(ros::Duration(1.0 / config_.diagnostics_rate_hz),
                                      [this](const ros::TimerEvent&) { publishDiagnostics(); });
  if (config_.autosave_period_s > 0.0) {  // wall time: what a crash loses is real time
    autosave_timer_ = nh.createWallTimer(ros::WallDuration(config_.autosave_period_s),
                                         [this](const ros::WallTimerEvent&) { autosave(); });
  }
  ROS_INFO("trav_tsdf: %.3f m voxels (%d per block side), %s integration from '%s' in '%s'",
           config_.layer.voxel_size_m, config_.layer.voxels_per_side,
           config_.integrator.method.c_str(), cloud_sub_.getTopic().c_str(),
           config_.world_frame.c_str());
}

void TravTsdfNode::restoreAutosave() {
  if (config_.autosave_path.empty() || ::access(config_.autosave_path.c_str(), F_OK) != 0) return;
  try {
    Layer loaded(config_.layer);
    loadLayer(config_.autosave_path, &loaded);
    if (loaded.voxelSize() != layer_->voxelSize() ||
        loaded.voxelsPerSide() != layer_->voxelsPerSide()) {
      throw MapIoError("it has another voxel or block size");
    }
    *layer_ = std::move(loaded);  // the integrator keeps pointing at *layer_
    restored_blocks_ = layer_->blockCount();
    full_map_pending_ = occupied_changed_ = mesh_changed_ = true;
    ROS_INFO("trav_tsdf: restored %zu blocks from the autosave '%s'", restored_blocks_,
             config_.autosave_path.c_str());
  } catch (const std::exception& e) {  // a bad autosave never stops the node: it starts empty
    ROS_WARN("trav_tsdf: autosave '%s' not restored, starting with an empty map: %s",
             config_.autosave_path.c_str(), e.what());
  }
}

void TravTsdfNode::autosave() {
  if (!autosave_pending_) return;
  try {
    saveLayer(*layer_, config_.autosave_path);  // atomic: a crash mid-save keeps the last one
    autosave_pending_ = false;
    ++autosaves_;
  } catch (const std::exception& e) {
    ++autosave_failures_;
    ROS_WARN_THROTTLE(60.0, "trav_tsdf: autosave failed (%zu so far): %s", autosave_failures_,
                      e.what());
  }
}

void TravTsdfNode::drop(const std::string& reason, const std::string& detail) {
  const std::size_t count = ++dropped_[reason];
  const ros::WallTime now = ros::WallTime::now();
  auto it = last_error_.find(reason);
  if (it != last_error_.end() && (now - it->second).toSec() < kErrorPeriodS) return;
  last_error_[reason] = now;
  ROS_ERROR("trav_tsdf: cloud dropped (%s, %zu so far): %s", reason.c_str(), count, detail.c_str());
}

std::optional<Transform> TravTsdfNode::lookup(const std::string& frame, const ros::Time& stamp) {
  try {
    return tf2::transformToEigen(tf_buffer_.lookupTransform(config_.world_frame, frame, stamp,
                                                            ros::Duration(config_.tf_timeout_s)));
  } catch (const tf2::TransformException& e) {
    drop("missing TF", "no transform " + config_.world_frame + " <- '" + frame + "' at " +
                           std::to_string(stamp.toSec()) + ": " + e.what());
    return std::nullopt;
  }
}

void TravTsdfNode::cloudCallback(const sensor_msgs::PointCloud2::ConstPtr& msg) {
  ++clouds_;
  TsdfInputCloud cloud;
  try {
    cloud = tsdfCloudFromMsg(*msg, config_.use_traversability);
  } catch (const std::exception& e) {
    drop("bad cloud", e.what());
    return;
  }
  points_nonfinite_ += cloud.nonfinite;
  if (cloud.points.empty()) {
    drop("empty cloud", "no finite points in frame '" + msg->header.frame_id + "' (" +
                            std::to_string(cloud.nonfinite) + " non-finite)");
    return;
  }
  const std::string sensor_frame =
      config_.sensor_frame.empty() ? msg->header.frame_id : config_.sensor_frame;
  const auto T_W_S = lookup(sensor_frame, msg->header.stamp);
  if (!T_W_S) return;
  if (sensor_frame != msg->header.frame_id) {  // e.g. points_traversability in the world frame
    const auto T_W_C = lookup(msg->header.frame_id, msg->header.stamp);
    if (!T_W_C) return;
    const Eigen::Affine3f T_S_C = (T_W_S->inverse() * *T_W_C).cast<float>();
    for (Vec3f& p : cloud.points) p = T_S_C * p;
  }
  {
    ScopedTimer timer(&integrate_time_);
    const int rows = cloud.rows > 1 ? cloud.rows : config_.image_rows;
    const int cols = cloud.rows > 1 ? cloud.cols : config_.image_cols;
    RangeImage image(RangeImage::fitGeometry(cloud.points, rows, cols), config_.range_image);
    points_ += image.build(cloud.points, cloud.traversability);
    last_stats_ = integrator_->integrate(*T_W_S, image);
  }
  if (config_.clear_unknown.enabled()) {
    // After the scan, so what it saw around the robot stays as seen (unknown_clearing.h).
    if (const auto T_W_B = lookup(config_.base_frame, msg->header.stamp)) {
      const float free_distance = config_.integrator.truncation_distance_m;
      voxels_cleared_ +=
          clearUnknownAroundBase(layer_.get(), T_W_B->translation(), config_.clear_unknown,
                                 config_.integrator.state.min_weight, free_distance);
    }
  }
  ++integrated_;
  last_stamp_ = msg->header.stamp;
  occupied_changed_ = mesh_changed_ = autosave_pending_ = true;
}

mmsg::VoxelBlockArray TravTsdfNode::blocksMsg(bool full_map, bool clear_changed) {
  VoxelBlockArray a = extractBlocks(layer_.get(), full_map, clear_changed);
  a.header.frame_id = config_.world_frame;
  a.header.stamp_ns = last_stamp_.toNSec();
  return toMsg(a);
}

void TravTsdfNode::onBlocksSubscriber(const ros::SingleSubscriberPublisher& pub) {
  // A late subscriber gets the whole map once; the changed blocks follow on the shared topic.
  pub.publish(blocksMsg(true, false));
  ++block_msgs_;
}

void TravTsdfNode::publishUpdates() {
  const mmsg::VoxelBlockArray blocks = blocksMsg(full_map_pending_, true);
  if (full_map_pending_ || !blocks.blocks.empty()) {
    blocks_pub_.publish(blocks);
    ++block_msgs_;
  }
  full_map_pending_ = false;
  if (!occupied_changed_ || occupied_pub_.getNumSubscribers() == 0) return;
  occupied_changed_ = false;
  const float occupied_m =
      config_.integrator.state.occupied_distance_voxels * static_cast<float>(layer_->voxelSize());
  std::vector<float> xyzt;
  for (const auto& kv : layer_->blocks()) {
    for (std::size_t i = 0; i < kv.second->voxelCount(); ++i) {
      const TsdfVoxel& v = kv.second->voxel(i);
      if (voxelState(v, occupied_m, config_.integrator.state.min_weight) != VoxelState::kOccupied) {
        continue;
      }
      const Vec3d c = layer_->voxelCenter(layer_->globalIndex(kv.first, i));
      xyzt.insert(xyzt.end(), {static_cast<float>(c.x()), static_cast<float>(c.y()),
                               static_cast<float>(c.z()), v.traversability});
    }
  }
  sensor_msgs::PointCloud2 out;
  out.header.frame_id = config_.world_frame;
  out.header.stamp = last_stamp_;
  const char* names[4] = {"x", "y", "z", "traversability"};
  for (std::uint32_t f = 0; f < 4; ++f) {
    sensor_msgs::PointField pf;
    pf.name = names[f];
    pf.offset = 4 * f;
    pf.datatype = sensor_msgs::PointField::FLOAT32;
    pf.count = 1;
    out.fields.push_back(pf);
  }
  out.height = 1;
  out.width = static_cast<std::uint32_t>(xyzt.size() / 4);
  out.point_step = 16;
  out.row_step = out.point_step * out.width;
  out.is_dense = false;  // NaN traversability where none was fused
  out.data.resize(xyzt.size() * 4);
  std::memcpy(out.data.data(), xyzt.data(), out.data.size());
  occupied_pub_.publish(out);
}

void TravTsdfNode::publishMesh() {
  if (!mesh_changed_ || mesh_pub_.getNumSubscribers() == 0) return;
  mesh_changed_ = false;
  const TsdfMesh mesh = extractMesh(*layer_, config_.integrator.state.min_weight);
  visualization_msgs::Marker m;
  m.header.frame_id = config_.world_frame;
  m.header.stamp = last_stamp_;
  m.ns = "tsdf_mesh";
  m.type = visualization_msgs::Marker::TRIANGLE_LIST;
  m.action =
      mesh.vertices.empty() ? visualization_msgs::Marker::DELETE : visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = 1.0;
  m.color.a = 1.f;
  m.points.resize(mesh.vertices.size());
  m.colors.resize(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    m.points[i].x = mesh.vertices[i].x();
    m.points[i].y = mesh.vertices[i].y();
    m.points[i].z = mesh.vertices[i].z();
    m.colors[i].r = mesh.colors[i].r;
    m.colors[i].g = mesh.colors[i].g;
    m.colors[i].b = mesh.colors[i].b;
    m.colors[i].a = 1.f;
  }
  mesh_pub_.publish(m);
}

void TravTsdfNode::publishDiagnostics() {
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  diagnostic_msgs::DiagnosticStatus s;
  s.name = ros::this_node::getName() + ": traversability TSDF";
  s.hardware_id = config_.world_frame;
  std::size_t dropped = 0;
  for (const auto& [reason, count] : dropped_) dropped += count;
  s.level =
      dropped > 0 ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK;
  s.message =
      std::to_string(integrated_) + " clouds integrated, " + std::to_string(dropped) + " dropped";
  auto add = [&s](const std::string& key, double v) { addValue(&s, key, v); };
  add("clouds_received", clouds_);
  add("clouds_integrated", integrated_);
  add("clouds_dropped", dropped);
  for (const auto& [reason, count] : dropped_) add("dropped: " + reason, count);
  add("points_integrated", points_);
  add("points_dropped_nonfinite", points_nonfinite_);
  add("integration_time_last_ms", 1e3 * integrate_time_.lastS());
  add("integration_time_mean_ms", 1e3 * integrate_time_.meanS());
  add("integration_time_max_ms", 1e3 * integrate_time_.maxS());
  add("last_voxel_updates", last_stats_.voxel_updates);
  add("blocks", layer_->blockCount());
  add("bytes", layer_->memoryBytes());
  add("block_messages", block_msgs_);
  add("unknown_voxels_cleared", voxels_cleared_);
  add("autosaves", autosaves_);
  add("autosave_failures", autosave_failures_);
  add("restored_blocks", restored_blocks_);
  array.status.push_back(s);
  diagnostics_pub_.publish(array);
}

bool TravTsdfNode::saveMap(mmsg::SaveMap::Request& req, mmsg::SaveMap::Response& res) {
  try {
    saveLayer(*layer_, req.path);
    res.success = true;
    res.message = "saved " + std::to_string(layer_->blockCount()) + " blocks to " + req.path;
  } catch (const std::exception& e) {
    res.success = false;
    res.message = e.what();
  }
  return true;
}

bool TravTsdfNode::loadMap(mmsg::LoadMap::Request& req, mmsg::LoadMap::Response& res) {
  try {
    Layer loaded(config_.layer);
    loadLayer(req.path, &loaded);
    if (loaded.voxelSize() != layer_->voxelSize() ||
        loaded.voxelsPerSide() != layer_->voxelsPerSide()) {
      throw MapIoError(req.path + " has " + std::to_string(loaded.voxelSize()) + " m voxels, " +
                       std::to_string(loaded.voxelsPerSide()) + " per block side; the node has " +
                       std::to_string(layer_->voxelSize()) + " m, " +
                       std::to_string(layer_->voxelsPerSide()));
    }
    *layer_ = std::move(loaded);  // the integrator keeps pointing at *layer_
    full_map_pending_ = occupied_changed_ = mesh_changed_ = autosave_pending_ = true;
    res.success = true;
    res.message = "loaded " + std::to_string(layer_->blockCount()) + " blocks from " + req.path;
  } catch (const std::exception& e) {
    res.success = false;
    res.message = std::string("map unchanged: ") + e.what();
  }
  return true;
}

bool TravTsdfNode::clearMap(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  layer_->clear();
  full_map_pending_ = occupied_changed_ = mesh_changed_ = autosave_pending_ = true;
  res.success = true;
  res.message = "map cleared";
  return true;
}

bool TravTsdfNode::exportOctomap(mmsg::SaveMap::Request& req, mmsg::SaveMap::Response& res) {
  try {
    const std::size_t occupied = me::exportOctomap(*layer_, config_.integrator.state, req.path);
    res.success = true;
    res.message = "wrote " + std::to_string(occupied) + " occupied voxels to " + req.path;
  } catch (const std::exception& e) {
    res.success = false;
    res.message = e.what();
  }
  return true;
}

}  // namespace me
