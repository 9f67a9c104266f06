#include "marsupial_explorer/ros/graph_planner_node.h"

#include "marsupial_explorer/planning/followed_path.h"
#include "marsupial_explorer/ros/conversions.h"
#include "marsupial_explorer/ros/diagnostics.h"
#include "marsupial_explorer/ros/param_reader.h"
#include "marsupial_explorer/ros/planner_params.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <marsupial_explorer/CandidatePathArray.h>
#include <marsupial_explorer/DeploymentZone.h>
#include <nav_msgs/Path.h>
#include <std_msgs/String.h>
#include <tf2_eigen/tf2_eigen.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>

namespace me {

namespace mmsg = ::marsupial_explorer;

void GraphPlannerNode::Config::validate() const {
  checkNotEmpty(map_frame, "map_frame");
  checkNotEmpty(base_frame, "base_frame");
  check(plan_rate_hz, GT, 0.0, "plan_rate_hz");
  check(transform_tolerance_s, GE, 0.0, "transform_tolerance_s");
  check(max_grid_age_s, GT, 0.0, "max_grid_age_s");
  checkInRange(body_above_base_m, -5.0, 5.0, "body_above_base_m");
  check(waypoint_lookahead_m, GT, 0.0, "waypoint_lookahead_m");
  check(handoff_distance_m, GT, 0.0, "handoff_distance_m");
  check(diagnostics_rate_hz, GT, 0.0, "diagnostics_rate_hz");
}

GraphPlannerNode::GraphPlannerNode(ros::NodeHandle& nh, ros::NodeHandle& nh_private)
    : tf_listener_(tf_buffer_) {
  ParamReader params(nh_private);
  params.optional("map_frame", &config_.map_frame)
      .optional("base_frame", &config_.base_frame)
      .optional("plan_rate_hz", &config_.plan_rate_hz)
      .optional("transform_tolerance_s", &config_.transform_tolerance_s)
      .optional("max_grid_age_s", &config_.max_grid_age_s)
      .optional("body_above_base_m", &config_.body_above_base_m)
      .optional("waypoint_lookahead_m", &config_.waypoint_lookahead_m)
      .optional("handoff_enabled", &config_.handoff_enabled)
      .optional("handoff_distance_m", &config_.handoff_distance_m)
      .optional("diagnostics_rate_hz", &config_.diagnostics_rate_hz);
  GraphPlannerParams planner_params;
  readPlannerParams(&params, &planner_params);
  HandoffClient::Config handoff;
  params.optional("handoff/service", &handoff.service)
      .optional("handoff/initial_backoff_s", &handoff.initial_backoff_s)
      .optional("handoff/max_backoff_s", &handoff.max_backoff_s)
      .optional("handoff/max_attempts", &handoff.max_attempts);
  StallMonitorConfig stall;
  params.optional("stall/timeout_s", &stall.timeout_s)
      .optional("stall/min_progress_m", &stall.min_progress_m)
      .optional("stall/min_turn_rad", &stall.min_turn_rad)
      .optional("stall/min_path_m", &stall.min_path_m)
      .optional("stall/keepout_ahead_m", &stall.keepout_ahead_m)
      .optional("stall/keepout_radius_m", &stall.keepout_radius_m)
      .optional("stall/keepout_half_height_m", &stall.keepout_half_height_m);
  config_.validate();
  planner_params.validate();
  handoff.validate();
  params.rejectUnknown();

  stall_ = std::make_unique<StallMonitor>(stall);
  mode_ = planner_params.planner.mode;
  planner_ = std::make_unique<HierarchicalPlanner>(planner_params.planner);
  mirror_ = std::make_unique<TsdfMirror>(planner_params.mirror);
  volume_ = std::make_unique<TsdfVolumetricMap>(mirror_->layer(), planner_params.volume);
  if (mode_ == PlannerMode::kGround && config_.handoff_enabled) {
    handoff_ = std::make_unique<HandoffClient>(nh, handoff);
  }
  // Unique across restarts, so the aerial side never mistakes a new handoff for a repeat.
  next_handoff_id_ = ros::WallTime::now().toNSec();

  path_pub_ = nh.advertise<nav_msgs::Path>("planned_path", 1);
  waypoint_pub_ = nh.advertise<geometry_msgs::PoseStamped>("way_point", 1);
  markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("graphs", 1);
  local_pub_ = nh.advertise<mmsg::NavigationGraph>("local_graph", 1);
  candidate_pub_ = nh.advertise<mmsg::NavigationGraph>("candidate_graph", 1);
  paths_pub_ = nh.advertise<mmsg::CandidatePathArray>("candidate_paths", 1);
  zone_pub_ = nh.advertise<mmsg::DeploymentZone>("deployment_zone", 1, true);
  status_pub_ = nh.advertise<std_msgs::String>("status", 1, true);
  diagnostics_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 5);
  if (mode_ == PlannerMode::kGround) {
    grid_sub_ = nh.subscribe("traversability_grid", 1, &GraphPlannerNode::gridCallback, this);
  } else {
    unified_sub_ = nh.subscribe("unified_graph", 5, &GraphPlannerNode::unifiedGraphCallback, this);
  }
  blocks_sub_ = nh.subscribe("tsdf_blocks", 20, &GraphPlannerNode::blocksCallback, this);
  plan_timer_ = nh.createTimer(ros::Duration(1.0 / config_.plan_rate_hz),
                               [this](const ros::TimerEvent&) { planCycle(); });
  diagnostics_timer_ = nh.createTimer(ros::Duration(1.0 / config_.diagnostics_rate_hz),
                                      [this](const ros::TimerEvent&) { publishDiagnostics(); });
  ROS_INFO("graph planner (%s) in '%s' following '%s' at %.1f Hz", plannerModeName(mode_),
           config_.map_frame.c_str(), config_.base_frame.c_str(), config_.plan_rate_hz);
}

void GraphPlannerNode::gridCallback(const mmsg::TraversabilityGrid::ConstPtr& msg) {
  try {
    TraversabilityGrid grid = fromMsg(*msg);
    if (grid.header.frame_id != config_.map_frame) {
      throw std::invalid_argument("frame '" + grid.header.frame_id + "' is not map_frame '" +
                                  config_.map_frame + "'");
    }
    terrain_ = std::make_unique<GridTerrainMap>(std::move(grid));
    grid_stamp_ = ros::Time::now();
  } catch (const std::exception& e) {
    ++grids_dropped_;
    ROS_WARN_THROTTLE(5.0, "traversability_grid dropped (%zu so far): %s", grids_dropped_,
                      e.what());
  }
}

void GraphPlannerNode::blocksCallback(const mmsg::VoxelBlockArray::ConstPtr& msg) {
  VoxelBlockArray update;
  std::vector<Vec3i> written;
  try {
    update = fromMsg(*msg);
    if (update.header.frame_id != config_.map_frame) {
      throw std::invalid_argument("frame '" + update.header.frame_id + "' is not map_frame '" +
                                  config_.map_frame + "'");
    }
    written = mirror_->apply(update);
  } catch (const std::exception& e) {
    ++block_updates_dropped_;
    ROS_WARN_THROTTLE(5.0, "tsdf_blocks update dropped (%zu so far): %s", block_updates_dropped_,
                      e.what());
    return;
  }
  ++block_updates_;
  warnOfDroppedValues();
  if (update.full_map) {
    volume_->markAllChanged();
  } else {
    volume_->markChanged(written);
  }
}

void GraphPlannerNode::warnOfDroppedValues() {
  const TsdfMirror::Stats& s = mirror_->stats();
  const std::uint64_t dropped = s.blocks_dropped + s.voxels_dropped + s.traversability_dropped;
  if (dropped == values_dropped_warned_) return;
  values_dropped_warned_ = dropped;
  ROS_WARN_THROTTLE(5.0,
                    "tsdf_blocks: dropped so far %lu blocks (index out of range), %lu voxels (NaN "
                    "distance or negative weight), %lu T^s values (outside [0, 1])",
                    static_cast<unsigned long>(s.blocks_dropped),
                    static_cast<unsigned long>(s.voxels_dropped),
                    static_cast<unsigned long>(s.traversability_dropped));
}

void GraphPlannerNode::unifiedGraphCallback(const mmsg::NavigationGraph::ConstPtr& msg) {
  try {
    const NavigationGraph graph = fromMsg(*msg);
    if (graph.header.frame_id != config_.map_frame) {
      throw std::invalid_argument("frame '" + graph.header.frame_id + "' is not map_frame");
    }
    const std::size_t kept = planner_->seedGlobalGraph(graph);
    ++unified_graphs_;
    ROS_INFO("unified graph of %zu nodes: %zu frontiers seeded", graph.nodes.size(), kept);
  } catch (const std::exception& e) {
    ROS_WARN("unified_graph ignored: %s", e.what());
  }
}

std::optional<PlanarPose> GraphPlannerNode::robotPose(const ros::Time& now) {
  geometry_msgs::TransformStamped tf;
  try {
    tf = tf_buffer_.lookupTransform(config_.map_frame, config_.base_frame, ros::Time(0));
  } catch (const tf2::TransformException& e) {
    ROS_WARN_THROTTLE(5.0, "no robot pose: %s", e.what());
    return std::nullopt;
  }
  if (!tf.header.stamp.isZero() &&
      (now - tf.header.stamp).toSec() > config_.transform_tolerance_s) {
    ROS_WARN_THROTTLE(5.0, "robot pose is %.2f s old (transform_tolerance_s %.2f)",
                      (now - tf.header.stamp).toSec(), config_.transform_tolerance_s);
    return std::nullopt;
  }
  const Eigen::Isometry3d T = tf2::transformToEigen(tf);
  PlanarPose pose;
  pose.position = T.translation() + Vec3d(0.0, 0.0, config_.body_above_base_m);
  const Vec3d x_axis = T.linear().col(0);
  pose.yaw = std::atan2(x_axis.y(), x_axis.x());
  if (!pose.position.allFinite() || !std::isfinite(pose.yaw)) return std::nullopt;
  return pose;
}

void GraphPlannerNode::planCycle() {
  const ros::Time now = ros::Time::now();
  const auto pose = robotPose(now);
  if (!pose) {
    ++skipped_no_pose_;
    status_ = "waiting: no robot pose";
    return;
  }
  if (mirror_->layer().blockCount() == 0) {
    ++skipped_no_map_;
    status_ = "waiting: no tsdf_blocks yet";
    return;
  }
  const TerrainMap* terrain = nullptr;
  if (mode_ == PlannerMode::kGround) {
    if (!terrain_) {
      ++skipped_no_terrain_;
      status_ = "waiting: no traversability_grid yet";
      return;
    }
    if ((now - grid_stamp_).toSec() > config_.max_grid_age_s) {
      ++skipped_stale_grid_;
      status_ = "waiting: traversability_grid is stale";
      ROS_WARN_THROTTLE(5.0, "traversability_grid is %.1f s old: not planning",
                        (now - grid_stamp_).toSec());
      return;
    }
    terrain = terrain_.get();
  }
  const ros::WallTime start = ros::WallTime::now();
  const PlanResult result = planner_->plan(*pose, terrain, *volume_);
  cycle_time_.add((ros::WallTime::now() - start).toSec());
  last_timing_ = result.timing;
  ++cycles_;
  status_ = plannerStatusName(result.status);
  if (status_ != logged_status_ || result.decision.approach != logged_approach_) {
    ROS_INFO("planner %s: %s", status_.c_str(), result.decision.reason.c_str());
    logged_status_ = status_;
    logged_approach_ = result.decision.approach;
  }
  const std::vector<Vec3d> path = publish(result, now);
  checkStall(result, *pose, path, now);
  maybeHandoff(result, *pose, now);
}

void GraphPlannerNode::checkStall(const PlanResult& r, const PlanarPose& robot,
                                  const std::vector<Vec3d>& path, const ros::Time& now) {
  // Only a robot sent to explore or reposition is expected to move: on the way to a deployment
  // zone it stops at the barrier by design.
  const bool moving =
      r.status == PlannerStatus::kExploring || r.status == PlannerStatus::kRepositioning;
  const auto zone = stall_->update(now.toSec(), robot, moving ? path : std::vector<Vec3d>());
  if (!zone) return;
  planner_->addKeepOut(*zone);
  ROS_WARN(
      "the robot has not moved for %.1f s along its path: keeping out of (%.2f, %.2f) "
      "within %.2f m from now on (%zu keep-outs)",
      stall_->config().timeout_s, zone->center_W.x(), zone->center_W.y(), zone->radius_m,
      planner_->keepOuts().size());
}

std::vector<Vec3d> GraphPlannerNode::publish(const PlanResult& r, const ros::Time& stamp) {
  const Header header{config_.map_frame, stamp.toNSec()};
  const NavigationGraph local = r.local.toNavigationGraph(GraphLevel::kLocal, header);
  const NavigationGraph candidate = r.candidate.toNavigationGraph(GraphLevel::kCandidate, header);
  local_pub_.publish(toMsg(local));
  candidate_pub_.publish(toMsg(candidate));
  mmsg::CandidatePathArray paths;
  paths.header = toMsg(header);
  for (const CandidatePath& p : r.candidatePaths()) paths.paths.push_back(toMsg(p));
  paths_pub_.publish(paths);

  // Handed off: the drone has taken over the mission; the carrier holds where it is (an empty
  // path stops it) instead of driving on to the barrier or repositioning.
  const std::vector<Vec3d> path = followedPath(r, handed_off_zone_.has_value());
  publishPath(path, stamp);

  visualization_msgs::MarkerArray markers = toMarkers(local, marker_config_);
  for (auto& m : toMarkers(candidate, marker_config_).markers) {
    if (m.action != visualization_msgs::Marker::DELETEALL) markers.markers.push_back(m);
  }
  if (r.deployment) {
    DeploymentZone core_zone = *r.deployment;
    core_zone.header = header;  // the core leaves the stamp to the node: this cycle's time
    mmsg::DeploymentZone zone = toMsg(core_zone);
    zone_pub_.publish(zone);
    markers.markers.push_back(cylinderMarker(zone.header, "deployment_zone", 0, core_zone.position,
                                             1.5, 0.1, Rgb{1.0f, 0.4f, 0.0f}, 0.7f));
  }
  std_msgs::Header keep_out_header;
  keep_out_header.frame_id = config_.map_frame;
  keep_out_header.stamp = stamp;
  for (const KeepOut& k : planner_->keepOuts()) {
    markers.markers.push_back(cylinderMarker(
        keep_out_header, "keep_outs", static_cast<int>(markers.markers.size()), k.center_W,
        2.0 * k.radius_m, 2.0 * k.half_height_m, Rgb{0.9f, 0.0f, 0.0f}, 0.4f));
  }
  markers_pub_.publish(markers);
  std_msgs::String status;
  status.data = status_;
  status_pub_.publish(status);
  return path;
}

void GraphPlannerNode::publishPath(const std::vector<Vec3d>& path, const ros::Time& stamp) {
  nav_msgs::Path msg;
  msg.header.frame_id = config_.map_frame;
  msg.header.stamp = stamp;
  for (std::size_t i = 0; i < path.size(); ++i) {
    geometry_msgs::PoseStamped p;
    p.header = msg.header;
    p.pose.position.x = path[i].x();
    p.pose.position.y = path[i].y();
    p.pose.position.z = path[i].z();
    Vec3d d = Vec3d::UnitX();
    if (i + 1 < path.size()) {
      d = path[i + 1] - path[i];
    } else if (i > 0) {
      d = path[i] - path[i - 1];
    }
    const double yaw = std::atan2(d.y(), d.x());
    p.pose.orientation.z = std::sin(yaw / 2);
    p.pose.orientation.w = std::cos(yaw / 2);
    msg.poses.push_back(p);
  }
  path_pub_.publish(msg);
  // The way point: the first pose at least waypoint_lookahead_m along the path, else the last.
  if (const auto k = waypointIndex(path, config_.waypoint_lookahead_m)) {
    waypoint_pub_.publish(msg.poses[*k]);
  }
}

void GraphPlannerNode::maybeHandoff(const PlanResult& r, const PlanarPose& robot,
                                    const ros::Time& stamp) {
  // One drone, one handoff: a later zone (the decision flickered) is not handed off again.
  if (!handoff_ || !r.deployment || handed_off_zone_) return;
  // The robot drives the drone to the zone first (the published path ends there).
  const double to_zone = (r.deployment->position - robot.position).head<2>().norm();
  if (to_zone > config_.handoff_distance_m) return;
  const auto unified = planner_->unifiedGraph(r, Header{config_.map_frame, stamp.toNSec()});
  if (!unified) return;
  HandoffRequest request{HandoffId(next_handoff_id_), *unified, *r.deployment};
  // The core's zone carries no header; the aerial side validates its frame (map_frame).
  request.deployment.header = unified->header;
  // The full map's size next to the graph's: "graph, not map", from the mirror.
  const std::uint64_t map_bytes = mirror_->layer().voxelCount() * sizeof(TsdfVoxel);
  if (handoff_->submit(request, map_bytes)) {
    ROS_INFO("deployment zone %lu: handing off %zu nodes as handoff %lu", r.deployment->id.value(),
             unified->nodes.size(), next_handoff_id_);
    ++next_handoff_id_;
    handed_off_zone_ = r.deployment->id;
  }
}

void GraphPlannerNode::publishDiagnostics() {
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  diagnostic_msgs::DiagnosticStatus s;
  s.name = ros::this_node::getName() + ": planner";
  s.hardware_id = config_.base_frame;
  const TsdfMirror::Stats& mirror = mirror_->stats();
  const bool drops = grids_dropped_ + block_updates_dropped_ + mirror.blocks_dropped +
                         mirror.voxels_dropped + mirror.traversability_dropped >
                     0;
  s.level = drops ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK;
  s.message = status_;
  auto add = [&s](const std::string& key, const std::string& value) { addValue(&s, key, value); };
  add("cycles", std::to_string(cycles_));
  add("stalls", std::to_string(stall_->stalls()));
  add("keep_outs", std::to_string(planner_->keepOuts().size()));
  add("cycle_time_mean_ms", std::to_string(1e3 * cycle_time_.meanS()));
  add("cycle_time_max_ms", std::to_string(1e3 * cycle_time_.maxS()));
  add("stage_local_graph_ms", std::to_string(1e3 * last_timing_.local_graph_s));
  add("stage_gains_ms", std::to_string(1e3 * last_timing_.gains_s));
  add("stage_dijkstra_ms", std::to_string(1e3 * last_timing_.dijkstra_s));
  add("stage_pathways_ms", std::to_string(1e3 * last_timing_.pathways_s));
  add("stage_clustering_ms", std::to_string(1e3 * last_timing_.clustering_s));
  add("stage_confidence_ms", std::to_string(1e3 * last_timing_.confidence_s));
  add("skipped_no_pose", std::to_string(skipped_no_pose_));
  add("skipped_no_map", std::to_string(skipped_no_map_));
  add("skipped_no_terrain", std::to_string(skipped_no_terrain_));
  add("skipped_stale_grid", std::to_string(skipped_stale_grid_));
  add("grids_dropped", std::to_string(grids_dropped_));
  add("block_updates", std::to_string(block_updates_));
  add("block_updates_dropped", std::to_string(block_updates_dropped_));
  add("geometry_changes_refused", std::to_string(mirror.geometry_changes_refused));
  add("blocks_dropped", std::to_string(mirror.blocks_dropped));
  add("voxels_dropped", std::to_string(mirror.voxels_dropped));
  add("traversability_dropped", std::to_string(mirror.traversability_dropped));
  add("unified_graphs", std::to_string(unified_graphs_));
  if (handoff_) {
    const auto o = handoff_->outcome();
    add("handoff_state", handoffStateName(o.state));
    add("handoff_message", o.message);
  }
  array.status.push_back(s);
  diagnostics_pub_.publish(array);
}

}  // namespace me
