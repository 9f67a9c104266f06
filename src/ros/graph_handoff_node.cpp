#include "marsupial_explorer/ros/graph_handoff_node.h"

#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/handoff/graph_transform.h"
#include "marsupial_explorer/ros/cloud_decode.h"
#include "marsupial_explorer/ros/conversions.h"
#include "marsupial_explorer/ros/diagnostics.h"
#include "marsupial_explorer/ros/handoff_log.h"
#include "marsupial_explorer/ros/param_reader.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <marsupial_explorer/DeploymentZone.h>
#include <marsupial_explorer/HandoffLog.h>
#include <marsupial_explorer/NavigationGraph.h>
#include <tf2_eigen/tf2_eigen.h>

#include <algorithm>

namespace me {

namespace mmsg = ::marsupial_explorer;

void GraphHandoffNode::Config::validate() const {
  checkNotEmpty(map_frame, "map_frame");
  checkNotEmpty(aerial_frame, "aerial_frame");
  if (!T_map_aerialodom.empty() && T_map_aerialodom.size() != 4) {
    throw ConfigError("T_map_aerialodom", "must be empty or [x, y, z, yaw]");
  }
  for (double v : T_map_aerialodom) {
    if (!std::isfinite(v)) throw ConfigError("T_map_aerialodom", "must be finite");
  }
  check(max_scan_age_s, GT, 0.0, "max_scan_age_s");
  check(scan_queue_size, GT, 0, "scan_queue_size");
  check(remembered_ids, GT, 0, "remembered_ids");
  check(diagnostics_rate_hz, GT, 0.0, "diagnostics_rate_hz");
}

namespace {

// The ROS parameters of the co-localization core (prefix `colocalizer/`).
void readColocalizer(ParamReader& p, ScanColocalizerConfig* c) {
  int min_points = static_cast<int>(c->min_points);
  p.optional("colocalizer/max_range_m", &c->max_range_m)
      .optional("colocalizer/feature_voxel_size_m", &c->feature_voxel_size_m)
      .optional("colocalizer/normal_radius_m", &c->normal_radius_m)
      .optional("colocalizer/feature_radius_m", &c->feature_radius_m)
      .optional("colocalizer/mutual_matches", &c->mutual_matches)
      .optional("colocalizer/ransac_max_iterations", &c->ransac.max_iterations)
      .optional("colocalizer/ransac_confidence", &c->ransac.confidence)
      .optional("colocalizer/ransac_inlier_distance_m", &c->ransac.inlier_distance_m)
      .optional("colocalizer/ransac_edge_similarity", &c->ransac.edge_similarity)
      .optional("colocalizer/ransac_min_inliers", &c->ransac.min_inliers)
      .optional("colocalizer/voxel_size_m", &c->voxel_size_m)
      .optional("colocalizer/gicp_max_correspondence_m", &c->gicp_max_correspondence_m)
      .optional("colocalizer/gicp_iterations", &c->gicp_iterations)
      .optional("colocalizer/inlier_distance_m", &c->inlier_distance_m)
      .optional("colocalizer/accept_inlier_fraction", &c->accept_inlier_fraction)
      .optional("colocalizer/accept_rmse_m", &c->accept_rmse_m)
      .optional("colocalizer/min_points", &min_points);
  if (min_points < 1) throw ConfigError("colocalizer/min_points", "must be > 0");
  c->min_points = static_cast<std::size_t>(min_points);
}

// The ROS parameters of the validation limits (prefix `limits/`).
void readLimits(ParamReader& p, HandoffLimits* l) {
  int max_nodes = static_cast<int>(l->max_nodes), max_edges = static_cast<int>(l->max_edges);
  p.optional("limits/max_nodes", &max_nodes)
      .optional("limits/max_edges", &max_edges)
      .optional("limits/max_abs_coordinate_m", &l->max_abs_coordinate_m);
  if (max_nodes < 1) throw ConfigError("limits/max_nodes", "must be > 0");
  if (max_edges < 1) throw ConfigError("limits/max_edges", "must be > 0");
  l->max_nodes = static_cast<std::size_t>(max_nodes);
  l->max_edges = static_cast<std::size_t>(max_edges);
}

/// The finite points of a cloud moved by T, or the reason it is refused (a malformed cloud, or
/// one without a single finite point).
std::string cloudPoints(const sensor_msgs::PointCloud2& cloud, const Transform& T,
                        std::vector<Vec3f>* points) {
  DecodedCloud c = decodeCloud(cloud);
  if (!c.ok()) return c.error;
  if (c.points.empty()) {
    return "no finite points (" + std::to_string(c.nonfinite) + " non-finite of " +
           std::to_string(static_cast<std::size_t>(cloud.width) * cloud.height) + ")";
  }
  const Eigen::Isometry3f Tf = T.cast<float>();
  for (Vec3f& p : c.points) p = Tf * p;
  *points = std::move(c.points);
  return "";
}

}  // namespace

GraphHandoffNode::GraphHandoffNode(ros::NodeHandle& nh, ros::NodeHandle& nh_private) {
  ParamReader params(nh_private);
  params.optional("map_frame", &config_.map_frame)
      .optional("aerial_frame", &config_.aerial_frame)
      .optional("T_map_aerialodom", &config_.T_map_aerialodom)
      .optional("use_tf", &config_.use_tf)
      .optional("publish_tf", &config_.publish_tf)
      .optional("max_scan_age_s", &config_.max_scan_age_s)
      .optional("scan_queue_size", &config_.scan_queue_size)
      .optional("remembered_ids", &config_.remembered_ids)
      .optional("diagnostics_rate_hz", &config_.diagnostics_rate_hz);
  ScanColocalizerConfig colocalizer;
  readColocalizer(params, &colocalizer);
  HandoffLimits limits;
  readLimits(params, &limits);
  limits.frames = {config_.map_frame};
  config_.validate();
  params.rejectUnknown();
  colocalizer_ = std::make_unique<ScanColocalizer>(colocalizer);
  registry_ = std::make_unique<HandoffRegistry>(
      limits, [this](const HandoffRequest& r) { return apply(r); },
      static_cast<std::size_t>(config_.remembered_ids));
  if (config_.T_map_aerialodom.size() == 4) {
    const auto& v = config_.T_map_aerialodom;
    T_map_aerial_ = makeTransformXyzYaw(v[0], v[1], v[2], v[3]);
  }
  tf_listener_ = std::make_unique<tf2_ros::TransformListener>(tf_buffer_);

  graph_pub_ = nh.advertise<mmsg::NavigationGraph>("unified_graph", 1, true);
  zone_pub_ = nh.advertise<mmsg::DeploymentZone>("deployment_zone", 1, true);
  log_pub_ = nh.advertise<mmsg::HandoffLog>("handoff_log", 20);
  diagnostics_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 5);
  // The scan waits in the filter until TF can move it into aerial_frame; the callback then runs
  // on this node's queue, and the services are never held behind a TF wait.
  scan_sub_.subscribe(nh, "points", 2);
  scan_filter_ = std::make_unique<tf2_ros::MessageFilter<sensor_msgs::PointCloud2>>(
      scan_sub_, tf_buffer_, config_.aerial_frame,
      static_cast<std::uint32_t>(config_.scan_queue_size), nh);
  scan_filter_->registerCallback(&GraphHandoffNode::scanCallback, this);
  scan_filter_->registerFailureCallback(
      [this](const sensor_msgs::PointCloud2::ConstPtr& msg,
             tf2_ros::filter_failure_reasons::FilterFailureReason reason) {
        scanDropped(msg, reason);
      });
  colocalize_srv_ = nh.advertiseService("colocalize", &GraphHandoffNode::colocalize, this);
  handoff_srv_ = nh.advertiseService("handoff_graph", &GraphHandoffNode::handoffGraph, this);
  diagnostics_timer_ = nh.createTimer(ros::Duration(1.0 / config_.diagnostics_rate_hz),
                                      [this](const ros::TimerEvent&) { publishDiagnostics(); });
  ROS_INFO("graph handoff: graphs in '%s' -> '%s' (%s)", config_.map_frame.c_str(),
           config_.aerial_frame.c_str(),
           T_map_aerial_ ? "prior transform set" : "waiting for co-localization");
}

void GraphHandoffNode::scanDropped(const sensor_msgs::PointCloud2::ConstPtr& msg,
                                   tf2_ros::filter_failure_reasons::FilterFailureReason reason) {
  const std::size_t n = ++scans_dropped_;
  const char* why = reason == tf2_ros::filter_failure_reasons::EmptyFrameID ? "no frame_id"
                    : reason == tf2_ros::filter_failure_reasons::OutTheBack
                        ? "older than the TF buffer"
                        : "no TF before newer scans filled the queue";
  ROS_WARN_THROTTLE(5.0, "aerial scan in '%s' dropped: %s (%zu dropped so far)",
                    msg->header.frame_id.c_str(), why, n);
}

void GraphHandoffNode::scanCallback(const sensor_msgs::PointCloud2::ConstPtr& msg) {
  std::string why;
  std::vector<Vec3f> scan;
  try {
    // The filter let the scan through: its transform is in the buffer, so this does not wait.
    why = cloudPoints(*msg,
                      tf2::transformToEigen(tf_buffer_.lookupTransform(
                          config_.aerial_frame, msg->header.frame_id, msg->header.stamp)),
                      &scan);
  } catch (const tf2::TransformException& e) {
    why = e.what();
  }
  if (!why.empty()) {  // the latest good scan stays
    // Counted outside the macro: a throttled ROS_WARN evaluates its arguments only when it prints.
    const std::size_t dropped = ++scans_dropped_;
    ROS_WARN_THROTTLE(5.0, "aerial scan dropped (%zu so far): %s", dropped, why.c_str());
    return;
  }
  aerial_scan_ = std::move(scan);
  ++scans_accepted_;
  aerial_scan_stamp_ = msg->header.stamp.isZero() ? ros::Time::now() : msg->header.stamp;
}

bool GraphHandoffNode::colocalize(mmsg::Colocalize::Request& req, mmsg::Colocalize::Response& res) {
  ++colocalize_calls_;
  res.success = false;
  if (req.scan.header.frame_id != config_.map_frame) {
    res.message = "refused: the ground scan is in '" + req.scan.header.frame_id + "', not '" +
                  config_.map_frame + "'";
  } else if (aerial_scan_.empty()) {
    res.message =
        "refused: no aerial scan received on '" + scan_sub_.getSubscriber().getTopic() + "' yet";
  } else if ((ros::Time::now() - aerial_scan_stamp_).toSec() > config_.max_scan_age_s) {
    res.message = "refused: the latest aerial scan is older than " +
                  std::to_string(config_.max_scan_age_s) + " s";
  }
  if (!res.message.empty()) {
    ++colocalize_refused_;
    ROS_WARN("colocalize %s", res.message.c_str());
    return true;
  }
  std::vector<Vec3f> ground;
  if (const std::string why = cloudPoints(req.scan, Transform::Identity(), &ground); !why.empty()) {
    ++colocalize_refused_;
    res.message = "refused: the ground scan is malformed: " + why;
    ROS_WARN("colocalize %s", res.message.c_str());
    return true;
  }
  // Source = the aerial scan (aerial_frame), target = the ground scan (map): T_map_aerial.
  const ColocalizationResult r = colocalizer_->align(aerial_scan_, ground);
  res.success = r.success;
  res.fitness = r.fitness;
  res.message = r.message + " (" + std::to_string(r.time_s) + " s)";
  res.T_map_aerialodom = me::toMsg(r.T_target_source);
  if (!r.success) {
    ++colocalize_failed_;
    ROS_WARN("colocalize %s", res.message.c_str());
    return true;
  }
  T_map_aerial_ = r.T_target_source;
  colocalized_ = true;
  if (config_.publish_tf) {
    geometry_msgs::TransformStamped tf = tf2::eigenToTransform(r.T_target_source);
    tf.header.stamp = ros::Time::now();
    tf.header.frame_id = config_.map_frame;
    tf.child_frame_id = config_.aerial_frame;
    static_tf_.sendTransform(tf);
  }
  ROS_INFO("colocalize %s", res.message.c_str());
  return true;
}

std::optional<Transform> GraphHandoffNode::aerialFromMap(std::string* why) const {
  if (T_map_aerial_) return T_map_aerial_->inverse();
  if (config_.use_tf) {
    try {
      return tf2::transformToEigen(
          tf_buffer_.lookupTransform(config_.aerial_frame, config_.map_frame, ros::Time(0)));
    } catch (const tf2::TransformException& e) {
      *why = "no transform '" + config_.map_frame + "' -> '" + config_.aerial_frame +
             "' (not co-localized, no prior, TF: " + e.what() + ")";
      return std::nullopt;
    }
  }
  *why = "not co-localized yet and no T_map_aerialodom prior: call colocalize first";
  return std::nullopt;
}

bool GraphHandoffNode::handoffGraph(mmsg::HandoffGraph::Request& req,
                                    mmsg::HandoffGraph::Response& res) {
  ++handoffs_;
  HandoffResponse response;
  HandoffRequest request;
  try {
    request = fromMsg(req);
  } catch (const std::exception& e) {
    response.message = std::string("refused: malformed request: ") + e.what();
    res = toMsg(response);
    log(req, response, mmsg::HandoffLog::REFUSED);
    return true;
  }
  // Not yet transformable is not an answer to remember: the same id may succeed later.
  std::string why;
  const std::optional<Transform> T_aerial_map = aerialFromMap(&why);
  if (!T_aerial_map) {
    response.message = "refused: " + why;
    res = toMsg(response);
    log(req, response, mmsg::HandoffLog::REFUSED);
    return true;
  }
  T_aerial_map_apply_ = *T_aerial_map;
  const std::size_t repeated_before = registry_->repeatedCount();
  response = registry_->handle(request);
  const bool repeated = registry_->repeatedCount() != repeated_before;
  res = toMsg(response);
  log(req, response,
      repeated ? mmsg::HandoffLog::REPEATED
               : (response.accepted ? mmsg::HandoffLog::ACCEPTED : mmsg::HandoffLog::REFUSED));
  return true;
}

std::uint32_t GraphHandoffNode::apply(const HandoffRequest& request) {
  NavigationGraph graph = transformGraph(request.graph, T_aerial_map_apply_, config_.aerial_frame);
  const DeploymentZone zone =
      transformZone(request.deployment, T_aerial_map_apply_, config_.aerial_frame);
  graph_pub_.publish(toMsg(graph));
  zone_pub_.publish(toMsg(zone));
  const auto frontiers = std::count_if(graph.nodes.begin(), graph.nodes.end(),
                                       [](const GraphNode& n) { return n.is_frontier; });
  ROS_INFO("handoff %lu applied: %zu nodes, %zu edges, %ld frontiers in '%s'",
           static_cast<unsigned long>(request.id.value()), graph.nodes.size(), graph.edges.size(),
           static_cast<long>(frontiers), config_.aerial_frame.c_str());
  return static_cast<std::uint32_t>(frontiers);
}

void GraphHandoffNode::log(const mmsg::HandoffGraph::Request& req, const HandoffResponse& response,
                           std::uint8_t outcome) {
  switch (outcome) {
    case mmsg::HandoffLog::ACCEPTED:
      ++handoffs_accepted_;
      break;
    case mmsg::HandoffLog::REPEATED:
      ++handoffs_repeated_;
      break;
    default:
      ++handoffs_refused_;
  }
  // The map stays on the ground robot: its size arrives as a number in the request.
  log_pub_.publish(makeHandoffLog(req, outcome, response.message, "aerial",
                                  response.frontiers_accepted, 0, req.map_bytes));
  ROS_INFO("handoff %lu %s (call %zu, %s): %s", static_cast<unsigned long>(req.id),
           handoffOutcomeName(outcome), handoffs_,
           colocalized_ ? "co-localized" : "prior transform", response.message.c_str());
}

void GraphHandoffNode::publishDiagnostics() {
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  diagnostic_msgs::DiagnosticStatus s;
  s.name = ros::this_node::getName() + ": graph handoff";
  s.hardware_id = config_.aerial_frame;
  const bool drops = scans_dropped_ > 0 || handoffs_refused_ > 0 || colocalize_refused_ > 0;
  s.level = drops ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK;
  s.message = colocalized_    ? "co-localized"
              : T_map_aerial_ ? "prior transform"
                              : "not co-localized";
  auto add = [&s](const std::string& key, double v) { addValue(&s, key, v); };
  add("scans_accepted", scans_accepted_);
  add("scans_dropped", scans_dropped_.load());
  add("aerial_scan_points", aerial_scan_.size());
  add("handoff_calls", handoffs_);
  add("handoffs_accepted", handoffs_accepted_);
  add("handoffs_refused", handoffs_refused_);
  add("handoffs_repeated", handoffs_repeated_);
  add("colocalize_calls", colocalize_calls_);
  add("colocalize_refused", colocalize_refused_);
  add("colocalize_failed", colocalize_failed_);
  array.status.push_back(s);
  diagnostics_pub_.publish(array);
}

}  // namespace me
