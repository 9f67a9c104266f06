#include "marsupial_explorer/ros/mission_sim_node.h"

#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/ros/diagnostics.h"
#include "marsupial_explorer/ros/param_reader.h"
#include "marsupial_explorer/ros/sim_bag_writer.h"
#include "marsupial_explorer/ros/sim_conversions.h"
#include "marsupial_explorer/sim/world_builder.h"

#include <rosgraph_msgs/Clock.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cmath>

namespace me {
namespace {

namespace mmsg = ::marsupial_explorer;

/// A robot's LiDAR from `prefix` (ground/lidar/ or aerial/lidar/): the fan and the range; noise,
/// dropout and scan period stay the model's. An invalid value is a ConfigError naming its key.
LidarModel::Config lidarConfig(ParamReader& params, const std::string& prefix) {
  LidarModel::Config c;
  params.optional(prefix + "beams", &c.beams)
      .optional(prefix + "columns", &c.columns)
      .optional(prefix + "vertical_fov_deg", &c.vertical_fov_deg)
      .optional(prefix + "vertical_center_deg", &c.vertical_center_deg)
      .optional(prefix + "min_range_m", &c.min_range_m)
      .optional(prefix + "max_range_m", &c.max_range_m);
  try {
    c.validate();
  } catch (const ConfigError& e) {
    const std::string what = e.what(), head = "parameter '" + e.parameter() + "' ";
    throw ConfigError(prefix + e.parameter(),
                      what.rfind(head, 0) == 0 ? what.substr(head.size()) : what);
  }
  return c;
}

// Frames and topics of the aerial robot (DESIGN.md §3); the ground robot's are make_bag's.
constexpr char kAerialOdomFrame[] = "aerial/odom";
constexpr char kAerialBaseFrame[] = "aerial/base_link";
constexpr char kAerialLidarFrame[] = "aerial/lidar";
constexpr char kAerialLidarTopic[] = "/aerial/lidar/points";
constexpr char kAerialOdomTopic[] = "/aerial/odom";
constexpr char kAerialTruePoseTopic[] = "/ground_truth/aerial_pose";

enum class Stream : std::uint64_t { kGroundLidar = 1, kCamera = 2, kAerialLidar = 3 };

/// Independent noise per stream and message, like make_bag.
std::uint64_t streamSeed(std::uint64_t seed, Stream s, std::uint64_t i) {
  SplitMix64 g(seed ^ (static_cast<std::uint64_t>(s) << 56) ^ (i * 0x9E3779B97F4A7C15ull));
  return g.next();
}

std::uint64_t periodNs(double rate_hz) {
  return static_cast<std::uint64_t>(std::llround(1e9 / rate_hz));
}

}  // namespace

void MissionSimNode::Config::validate() const {
  checkNotEmpty(world, "world");
  check(rate, GT, 0.0, "rate");
  check(rate, LE, 100.0, "rate");
  check(physics_rate_hz, GT, 0.0, "physics_rate_hz");
  check(physics_rate_hz, LE, 1000.0, "physics_rate_hz");
  check(ground_lidar_rate_hz, GT, 0.0, "ground/lidar_rate_hz");
  check(ground_lidar_rate_hz, LE, physics_rate_hz, "ground/lidar_rate_hz");
  check(camera_rate_hz, GT, 0.0, "ground/camera_rate_hz");
  check(camera_rate_hz, LE, physics_rate_hz, "ground/camera_rate_hz");
  check(aerial_lidar_rate_hz, GT, 0.0, "aerial/lidar_rate_hz");
  check(aerial_lidar_rate_hz, LE, physics_rate_hz, "aerial/lidar_rate_hz");
  check(aerial_lidar_rate_mounted_hz, GE, 0.0, "aerial/lidar_rate_mounted_hz");
  check(aerial_lidar_rate_mounted_hz, LE, physics_rate_hz, "aerial/lidar_rate_mounted_hz");
  check(status_rate_hz, GT, 0.0, "status_rate_hz");
  checkOneOf(ground_command, {"planned_path", "way_point"}, "ground/command");
  checkOneOf(aerial_command, {"planned_path", "way_point"}, "aerial/command");
  check(command_timeout_s, GE, 0.0, "ground/command_timeout_s");
  checkNotEmpty(map_frame, "map_frame");
  if (aerial_odom_in_map.size() != 4) {
    throw ConfigError("aerial/odom_in_map", "must be [x, y, z, yaw]");
  }
  for (double v : aerial_odom_in_map) check(v, GT, -1e6, "aerial/odom_in_map");
  check(duration_s, GE, 0.0, "duration_s");
}

MissionSimNode::MissionSimNode(ros::NodeHandle& nh, ros::NodeHandle& nh_private) {
  ParamReader params(nh_private);
  int seed = static_cast<int>(config_.seed);
  double start_time_s = 1000.0;
  params.required("world", &config_.world)
      .optional("seed", &seed)
      .optional("rate", &config_.rate)
      .optional("physics_rate_hz", &config_.physics_rate_hz)
      .optional("start_time_s", &start_time_s)
      .optional("status_rate_hz", &config_.status_rate_hz)
      .optional("map_frame", &config_.map_frame)
      .optional("duration_s", &config_.duration_s)
      .optional("ground/lidar_rate_hz", &config_.ground_lidar_rate_hz)
      .optional("ground/camera_rate_hz", &config_.camera_rate_hz)
      .optional("ground/command", &config_.ground_command)
      .optional("ground/command_timeout_s", &config_.command_timeout_s)
      .optional("aerial/command", &config_.aerial_command)
      .optional("aerial/lidar_rate_hz", &config_.aerial_lidar_rate_hz)
      .optional("aerial/lidar_rate_mounted_hz", &config_.aerial_lidar_rate_mounted_hz)
      .optional("aerial/odom_in_map", &config_.aerial_odom_in_map);
  GroundDriverConfig gc;
  params.optional("ground/max_linear_mps", &gc.max_linear_mps)
      .optional("ground/max_angular_radps", &gc.max_angular_radps)
      .optional("ground/max_linear_accel_mps2", &gc.max_linear_accel_mps2)
      .optional("ground/max_angular_accel_radps2", &gc.max_angular_accel_radps2)
      .optional("ground/lookahead_m", &gc.lookahead_m)
      .optional("ground/max_path_deviation_m", &gc.max_path_deviation_m)
      .optional("ground/goal_tolerance_m", &gc.goal_tolerance_m)
      .optional("ground/turn_in_place_rad", &gc.turn_in_place_rad)
      .optional("ground/heading_gain", &gc.heading_gain);
  AerialDriverConfig ac;
  std::vector<double> mount = {ac.mount_xyz_m.x(), ac.mount_xyz_m.y(), ac.mount_xyz_m.z()};
  params.optional("aerial/mount_xyz_m", &mount)
      .optional("aerial/flight_height_m", &ac.flight_height_m)
      .optional("aerial/max_speed_mps", &ac.max_speed_mps)
      .optional("aerial/max_vertical_mps", &ac.max_vertical_mps)
      .optional("aerial/max_accel_mps2", &ac.max_accel_mps2)
      .optional("aerial/max_yaw_rate_radps", &ac.max_yaw_rate_radps)
      .optional("aerial/radius_m", &ac.radius_m)
      .optional("aerial/clearance_margin_m", &ac.clearance_margin_m)
      .optional("aerial/endurance_s", &ac.endurance_s)
      .optional("aerial/goal_tolerance_m", &ac.goal_tolerance_m)
      .optional("aerial/lookahead_m", &ac.lookahead_m);
  if (seed < 0) throw ConfigError("seed", "= " + std::to_string(seed) + " must be >= 0");
  config_.seed = static_cast<std::uint64_t>(seed);
  check(start_time_s, GT, 0.0, "start_time_s");
  if (mount.size() != 3) throw ConfigError("aerial/mount_xyz_m", "must be [x, y, z]");
  ac.mount_xyz_m = Vec3d(mount[0], mount[1], mount[2]);
  config_.validate();
  gc.validate();
  ac.validate();
  ground_lidar_ = LidarModel(lidarConfig(params, "ground/lidar/"));
  aerial_lidar_ = LidarModel(lidarConfig(params, "aerial/lidar/"));
  params.rejectUnknown();

  const std::string file = resolveWorldFile(config_.world, ME_WORLDS_DIR);
  world_ = std::make_unique<World>(World::fromYamlFile(file));
  const World::Info& info = world_->info();
  check_ = std::make_unique<TraversalCheck>(*world_, husky_, info.start_W);
  ground_ = std::make_unique<GroundDriver>(*check_, gc, info.start_W, info.start_yaw_rad);
  aerial_ = std::make_unique<AerialDriver>(*world_, ac, ground_->pose());
  const auto& o = config_.aerial_odom_in_map;
  T_map_aodom_ = makeTransformXyzYaw(o[0], o[1], o[2], o[3]);
  start_ns_ = static_cast<std::uint64_t>(std::llround(start_time_s * 1e9));

  clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  tf_pub_ = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
  tf_static_pub_ = nh.advertise<tf2_msgs::TFMessage>("/tf_static", 1, true);
  status_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("mission_sim/status", 10, true);
  g_lidar_pub_ = nh.advertise<sensor_msgs::PointCloud2>(kSimLidarTopic, 2);
  g_color_pub_ = nh.advertise<sensor_msgs::Image>(kSimColorTopic, 2);
  g_color_info_pub_ = nh.advertise<sensor_msgs::CameraInfo>(kSimColorInfoTopic, 2);
  g_depth_pub_ = nh.advertise<sensor_msgs::Image>(kSimDepthTopic, 2);
  g_depth_info_pub_ = nh.advertise<sensor_msgs::CameraInfo>(kSimDepthInfoTopic, 2);
  g_odom_pub_ = nh.advertise<nav_msgs::Odometry>(kSimOdomTopic, 10);
  g_truth_pub_ = nh.advertise<geometry_msgs::PoseStamped>(kSimTruePoseTopic, 10);
  g_class_pub_ = nh.advertise<sensor_msgs::Image>(kSimClassImageTopic, 2);
  a_lidar_pub_ = nh.advertise<sensor_msgs::PointCloud2>(kAerialLidarTopic, 2);
  a_odom_pub_ = nh.advertise<nav_msgs::Odometry>(kAerialOdomTopic, 10);
  a_truth_pub_ = nh.advertise<geometry_msgs::PoseStamped>(kAerialTruePoseTopic, 10);
  if (config_.ground_command == "planned_path") {
    path_sub_ = nh.subscribe("/ground/planned_path", 2, &MissionSimNode::pathCallback, this);
  } else {
    g_wp_sub_ = nh.subscribe("/ground/way_point", 2, &MissionSimNode::groundWaypointCallback, this);
  }
  if (config_.aerial_command == "planned_path") {
    a_path_sub_ =
        nh.subscribe("/aerial/planned_path", 2, &MissionSimNode::aerialPathCallback, this);
  } else {
    a_wp_sub_ = nh.subscribe("/aerial/way_point", 2, &MissionSimNode::aerialWaypointCallback, this);
  }
  // graph_handoff_node publishes unified_graph (latched) only when it accepted a handoff.
  unified_sub_ =
      nh.subscribe("/aerial/unified_graph", 1, &MissionSimNode::unifiedGraphCallback, this);

  // Static frames: map = ground/odom (odometry without drift starts as the truth, as in make_bag),
  // map -> aerial/odom, and the sensor mounts.
  const ros::Time t0 = ros::Time().fromNSec(start_ns_);
  tf2_msgs::TFMessage statics;
  statics.transforms = {
      toTransformStamped(Transform::Identity(), config_.map_frame, kSimOdomFrame, t0),
      toTransformStamped(husky_.T_B_L(), kSimBaseFrame, kSimLidarFrame, t0),
      toTransformStamped(husky_.T_B_C(), kSimBaseFrame, kSimCameraFrame, t0),
      toTransformStamped(T_map_aodom_, config_.map_frame, kAerialOdomFrame, t0),
      toTransformStamped(drone_.T_B_L(), kAerialBaseFrame, kAerialLidarFrame, t0)};
  tf_static_pub_.publish(statics);

  const double period = 1.0 / (config_.physics_rate_hz * config_.rate);
  wall_start_ = rtf_window_start_ = next_wall_ = ros::WallTime::now();
  timer_ =
      nh.createWallTimer(ros::WallDuration(std::min(period, 0.005)), &MissionSimNode::tick, this);
  ROS_INFO(
      "mission sim: world '%s' (%s), seed %lu, rate %.2f, %zu reachable floor cells; "
      "ground follows %s",
      info.name.c_str(), file.c_str(), static_cast<unsigned long>(config_.seed), config_.rate,
      check_->reachability().count(ReachabilityMap::State::kReachable),
      config_.ground_command.c_str());
}

void MissionSimNode::tick(const ros::WallTimerEvent&) {
  const ros::WallTime now = ros::WallTime::now();
  if (now < next_wall_) return;
  stepOnce();
  // Paced to `rate`. A sensor step that overran is caught up by the cheap physics steps after it;
  // more than kMaxLagS behind, the simulation slows down instead (sim time never jumps).
  constexpr double kMaxLagS = 0.25;
  next_wall_ += ros::WallDuration(1.0 / (config_.physics_rate_hz * config_.rate));
  if ((ros::WallTime::now() - next_wall_).toSec() > kMaxLagS) next_wall_ = ros::WallTime::now();
}

void MissionSimNode::stepOnce() {
  const double dt = 1.0 / config_.physics_rate_hz;
  const ros::Time stamp = ros::Time().fromNSec(start_ns_ + t_ns_);
  rosgraph_msgs::Clock clock;
  clock.clock = stamp;
  clock_pub_.publish(clock);
  if (step_ > 0) {
    if (config_.command_timeout_s > 0 && have_command_ &&
        (t_ns_ - last_command_ns_) * 1e-9 > config_.command_timeout_s) {
      ROS_WARN("mission sim: no ground command for %.1f s: the Husky stops",
               config_.command_timeout_s);
      ground_->clearGoal();
      have_command_ = false;
    }
    ground_->step(dt);
    aerial_->step(dt, ground_->pose());
  }
  publishTf(stamp);
  if (t_ns_ >= next_g_lidar_) {
    publishGroundLidar(stamp, g_lidar_index_++);
    next_g_lidar_ += periodNs(config_.ground_lidar_rate_hz);
  }
  if (t_ns_ >= next_camera_) {
    publishCamera(stamp, camera_index_++);
    next_camera_ += periodNs(config_.camera_rate_hz);
  }
  const double a_rate = aerial_->state() == AerialState::kMounted
                            ? config_.aerial_lidar_rate_mounted_hz
                            : config_.aerial_lidar_rate_hz;
  if (a_rate > 0 && t_ns_ >= next_a_lidar_) {
    publishAerialLidar(stamp, a_lidar_index_++);
    next_a_lidar_ = t_ns_ + periodNs(a_rate);
  }
  const bool changed = ground_->stuck() != last_stuck_ || ground_->fallen() != last_fallen_ ||
                       aerial_->state() != last_aerial_state_;
  if (ground_->stuck() && !last_stuck_) {
    ROS_WARN("mission sim: the Husky is stuck: %s", ground_->stuckReason().c_str());
  }
  if (ground_->fallen() && !last_fallen_) {
    ROS_ERROR("mission sim: FALL: the Husky %s (a real robot would have gone over the edge; held)",
              ground_->fallReason().c_str());
  }
  if (aerial_->state() != last_aerial_state_) {
    ROS_INFO("mission sim: drone %s (%s)", aerialStateName(aerial_->state()),
             aerial_->message().c_str());
  }
  last_stuck_ = ground_->stuck();
  last_fallen_ = ground_->fallen();
  last_aerial_state_ = aerial_->state();
  if (t_ns_ >= next_status_ || changed) {
    // Real-time factor over windows of at least 5 s of wall time.
    const double wall = (ros::WallTime::now() - rtf_window_start_).toSec();
    if (wall >= 5.0) {
      rtf_ = rtf_window_sim_s_ / wall;
      rtf_window_sim_s_ = 0.0;
      rtf_window_start_ = ros::WallTime::now();
    }
    publishStatus(stamp);
    if (t_ns_ >= next_status_) next_status_ += periodNs(config_.status_rate_hz);
  }
  if (t_ns_ >= next_log_) {
    // A one-line summary every 10 simulated seconds, for the console and the launch log.
    const Vec3d g = ground_->pose().translation(), a = aerial_->pose().translation();
    ROS_INFO(
        "mission sim t=%.0f s (rtf %.2f): ground (%.1f, %.1f, %.1f) %s%s, %.1f m, %zu cmds; "
        "drone %s (%.1f, %.1f, %.1f), endurance left %.0f s",
        t_ns_ * 1e-9, rtf_, g.x(), g.y(), g.z(), driveStateName(ground_->state()),
        ground_->stuck() ? " STUCK" : "", ground_->distanceDrivenM(), ground_commands_,
        aerialStateName(aerial_->state()), a.x(), a.y(), a.z(), aerial_->enduranceLeftS());
    next_log_ += periodNs(0.1);
  }
  ++step_;
  t_ns_ += periodNs(config_.physics_rate_hz);
  rtf_window_sim_s_ += dt;
  if (config_.duration_s > 0 && t_ns_ * 1e-9 > config_.duration_s) {
    ROS_INFO("mission sim: %.1f s of simulated time done (real-time factor %.2f overall)",
             config_.duration_s, t_ns_ * 1e-9 / (ros::WallTime::now() - wall_start_).toSec());
    publishStatus(stamp);
    timer_.stop();
    ros::shutdown();
  }
}

void MissionSimNode::publishTf(const ros::Time& stamp) {
  const Transform& T_W_G = ground_->pose();
  const Transform T_O_A = T_map_aodom_.inverse() * aerial_->pose();
  tf2_msgs::TFMessage tf;
  tf.transforms = {toTransformStamped(T_W_G, kSimOdomFrame, kSimBaseFrame, stamp),
                   toTransformStamped(T_O_A, kAerialOdomFrame, kAerialBaseFrame, stamp)};
  tf_pub_.publish(tf);
  g_odom_pub_.publish(toOdometry(T_W_G, ground_->linearSpeed(), ground_->angularSpeed(),
                                 kSimOdomFrame, kSimBaseFrame, stamp));
  g_truth_pub_.publish(toPoseStamped(T_W_G, config_.map_frame, stamp));
  const Vec3d v_body = aerial_->pose().linear().transpose() * aerial_->velocity();
  a_odom_pub_.publish(
      toOdometry(T_O_A, v_body.x(), 0.0, kAerialOdomFrame, kAerialBaseFrame, stamp));
  a_truth_pub_.publish(toPoseStamped(aerial_->pose(), config_.map_frame, stamp));
}

void MissionSimNode::publishGroundLidar(const ros::Time& stamp, std::uint64_t index) {
  if (g_lidar_pub_.getNumSubscribers() == 0) return;
  const LidarScan scan = ground_lidar_.scan(*world_, ground_->pose() * husky_.T_B_L(),
                                            streamSeed(config_.seed, Stream::kGroundLidar, index));
  g_lidar_pub_.publish(toPointCloud2(scan, kSimLidarFrame, stamp));
  ++g_lidar_count_;
}

void MissionSimNode::publishCamera(const ros::Time& stamp, std::uint64_t index) {
  const bool wanted = g_color_pub_.getNumSubscribers() + g_depth_pub_.getNumSubscribers() +
                          g_class_pub_.getNumSubscribers() >
                      0;
  if (!wanted) return;
  const RgbdFrame f = camera_.render(*world_, ground_->pose() * husky_.T_B_C(),
                                     streamSeed(config_.seed, Stream::kCamera, index));
  g_color_pub_.publish(toColorImage(f, kSimCameraFrame, stamp));
  g_color_info_pub_.publish(toCameraInfo(f.K, kSimCameraFrame, stamp));
  g_depth_pub_.publish(toDepthImage(f, kSimCameraFrame, stamp));
  g_depth_info_pub_.publish(toCameraInfo(f.K, kSimCameraFrame, stamp));
  g_class_pub_.publish(toLabelImage(f, kSimCameraFrame, stamp));
  ++camera_count_;
}

void MissionSimNode::publishAerialLidar(const ros::Time& stamp, std::uint64_t index) {
  if (a_lidar_pub_.getNumSubscribers() == 0) return;
  const LidarScan scan = aerial_lidar_.scan(*world_, aerial_->pose() * drone_.T_B_L(),
                                            streamSeed(config_.seed, Stream::kAerialLidar, index));
  a_lidar_pub_.publish(toPointCloud2(scan, kAerialLidarFrame, stamp));
  ++a_lidar_count_;
}

void MissionSimNode::publishStatus(const ros::Time& stamp) {
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = stamp;
  using diagnostic_msgs::DiagnosticStatus;
  DiagnosticStatus g;
  g.name = "mission_sim: ground";
  g.hardware_id = kSimBaseFrame;
  g.level = ground_->stuck() || ground_->fallen() ? DiagnosticStatus::ERROR : DiagnosticStatus::OK;
  g.message = ground_->fallen()  ? "fall: " + ground_->fallReason()
              : ground_->stuck() ? "stuck: " + ground_->stuckReason()
                                 : std::string(driveStateName(ground_->state()));
  const Vec3d pg = ground_->pose().translation();
  addValue(&g, "state", driveStateName(ground_->state()));
  addValue(&g, "stuck", ground_->stuck() ? "true" : "false");
  addValue(&g, "stuck_reason", ground_->stuckReason());
  addValue(&g, "stuck_events", std::to_string(ground_->stuckEvents()));
  addValue(&g, "fall", ground_->fallen() ? "true" : "false");
  addValue(&g, "fall_reason", ground_->fallReason());
  addValue(&g, "fall_events", std::to_string(ground_->fallEvents()));
  addValue(&g, "refused_steps", std::to_string(ground_->refusedSteps()));
  addValue(&g, "x", pg.x());
  addValue(&g, "y", pg.y());
  addValue(&g, "z", pg.z());
  addValue(&g, "distance_m", ground_->distanceDrivenM());
  addValue(&g, "commands", std::to_string(ground_commands_));
  addValue(&g, "commands_dropped", std::to_string(commands_dropped_));
  DiagnosticStatus a;
  a.name = "mission_sim: aerial";
  a.hardware_id = kAerialBaseFrame;
  a.level = aerial_->blocked() ? DiagnosticStatus::WARN : DiagnosticStatus::OK;
  a.message = aerial_->message();
  const Vec3d pa = aerial_->pose().translation();
  addValue(&a, "state", aerialStateName(aerial_->state()));
  addValue(&a, "flying", aerial_->airborne() ? "true" : "false");
  addValue(&a, "launch_reason", launch_reason_);
  addValue(&a, "flight_time_s", aerial_->flightTimeS());
  addValue(&a, "endurance_left_s", aerial_->enduranceLeftS());
  addValue(&a, "x", pa.x());
  addValue(&a, "y", pa.y());
  addValue(&a, "z", pa.z());
  addValue(&a, "distance_m", aerial_->distanceFlownM());
  addValue(&a, "max_speed_mps", aerial_->maxSpeedFlownMps());
  addValue(&a, "min_clearance_m",
           std::isfinite(aerial_->minClearanceM()) ? aerial_->minClearanceM() : -1.0);
  addValue(&a, "refused_steps", std::to_string(aerial_->refusedSteps()));
  addValue(&a, "waypoints", std::to_string(aerial_waypoints_));
  DiagnosticStatus c;
  c.name = "mission_sim: clock";
  c.hardware_id = world_->info().name;
  c.level = DiagnosticStatus::OK;
  const double wall = (ros::WallTime::now() - wall_start_).toSec();
  c.message = "sim " + std::to_string(t_ns_ * 1e-9) + " s";
  addValue(&c, "sim_time_s", t_ns_ * 1e-9);
  addValue(&c, "wall_time_s", wall);
  addValue(&c, "realtime_factor", rtf_);
  addValue(&c, "realtime_factor_overall", wall > 0 ? t_ns_ * 1e-9 / wall : 0.0);
  addValue(&c, "target_rate", config_.rate);
  addValue(&c, "ground_scans", std::to_string(g_lidar_count_));
  addValue(&c, "camera_frames", std::to_string(camera_count_));
  addValue(&c, "aerial_scans", std::to_string(a_lidar_count_));
  array.status = {g, a, c};
  status_pub_.publish(array);
}

bool MissionSimNode::toWorld(const std::string& frame, const Vec3d& p, bool aerial, Vec3d* p_W) {
  if (!p.allFinite()) {
    ++commands_dropped_;
    ROS_WARN_THROTTLE(5.0, "mission sim: non-finite command dropped (%zu so far)",
                      commands_dropped_);
    return false;
  }
  if (frame == config_.map_frame || (!aerial && frame == kSimOdomFrame)) {
    *p_W = p;
    return true;
  }
  if (aerial && frame == kAerialOdomFrame) {
    *p_W = T_map_aodom_ * p;
    return true;
  }
  ++commands_dropped_;
  ROS_WARN_THROTTLE(5.0, "mission sim: command in unknown frame '%s' dropped (%zu so far)",
                    frame.c_str(), commands_dropped_);
  return false;
}

bool MissionSimNode::pathToWorld(const nav_msgs::Path& msg, bool aerial,
                                 std::vector<Vec3d>* path_W) {
  for (const auto& ps : msg.poses) {
    Vec3d p_W;
    const auto& q = ps.pose.position;
    const std::string& frame =
        ps.header.frame_id.empty() ? msg.header.frame_id : ps.header.frame_id;
    if (!toWorld(frame, Vec3d(q.x, q.y, q.z), aerial, &p_W)) return false;
    path_W->push_back(p_W);
  }
  return true;
}

void MissionSimNode::pathCallback(const nav_msgs::Path::ConstPtr& msg) {
  std::vector<Vec3d> path;
  if (!pathToWorld(*msg, false, &path)) return;
  ground_->setPath(path);
  ++ground_commands_;
  have_command_ = !path.empty();
  last_command_ns_ = t_ns_;
}

void MissionSimNode::groundWaypointCallback(const geometry_msgs::PoseStamped::ConstPtr& msg) {
  Vec3d p_W;
  const auto& q = msg->pose.position;
  if (!toWorld(msg->header.frame_id, Vec3d(q.x, q.y, q.z), false, &p_W)) return;
  ground_->setGoal(p_W);
  ++ground_commands_;
  have_command_ = true;
  last_command_ns_ = t_ns_;
}

void MissionSimNode::aerialWaypointCallback(const geometry_msgs::PoseStamped::ConstPtr& msg) {
  Vec3d p_W;
  const auto& q = msg->pose.position;
  if (!toWorld(msg->header.frame_id, Vec3d(q.x, q.y, q.z), true, &p_W)) return;
  // The aerial planner plans while the drone rides; only airborne commands count.
  if (!aerial_->airborne()) return;
  aerial_->setWaypoint(p_W);
  ++aerial_waypoints_;
}

void MissionSimNode::aerialPathCallback(const nav_msgs::Path::ConstPtr& msg) {
  std::vector<Vec3d> path;
  if (!pathToWorld(*msg, true, &path)) return;
  // The aerial planner plans while the drone rides; only airborne commands count.
  if (!aerial_->airborne()) return;
  aerial_->setPath(path);
  ++aerial_waypoints_;
}

void MissionSimNode::unifiedGraphCallback(const mmsg::NavigationGraph::ConstPtr& msg) {
  launchAerial("unified graph of " + std::to_string(msg->nodes.size()) +
               " nodes accepted (/aerial/unified_graph)");
}

void MissionSimNode::launchAerial(const std::string& why) {
  if (!aerial_->launch()) return;
  launch_reason_ = why;
  ROS_INFO("mission sim: drone takes off: %s", why.c_str());
}

}  // namespace me
