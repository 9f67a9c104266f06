// MissionEvaluatorNode: subscriptions, TF and ground-truth poses, per-node CPU, the report service.
// The messages' evaluation is MissionEvaluation (mission_evaluation.cpp).
#include "marsupial_explorer/ros/mission_evaluator_node.h"

#include "marsupial_explorer/ros/diagnostics.h"
#include "marsupial_explorer/ros/mission_messages.h"
#include "marsupial_explorer/ros/node_cpu.h"
#include "marsupial_explorer/ros/param_reader.h"
#include "marsupial_explorer/sim/robot_model.h"

#include <tf2_eigen/tf2_eigen.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <optional>

namespace me {
namespace {

Transform poseToTransform(const geometry_msgs::Pose& p) {
  Quatd q(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
  Transform T = Transform::Identity();
  if (!(q.norm() > 1e-6) || !std::isfinite(q.norm())) {
    T.matrix().setConstant(kNoValue);
    return T;
  }
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Vec3d(p.position.x, p.position.y, p.position.z);
  return T;
}

}  // namespace

MissionEvaluatorNode::MissionEvaluatorNode(ros::NodeHandle& nh, ros::NodeHandle& pnh)
    : tf_listener_(tf_buffer_) {
  MissionEvaluation::Config c;
  c.worlds_dir = ME_WORLDS_DIR;
  ParamReader p(pnh);
  p.required("world", &c.world)
      .optional("worlds_dir", &c.worlds_dir)
      .optional("map_frame", &c.map_frame)
      .optional("voxel_size_m", &c.grid.voxel_size_m)
      .optional("sample_period_s", &c.coverage.min_update_period_s)
      .optional("takeoff_separation_m", &c.takeoff_separation_m)
      .optional("report_dir", &report_dir_)
      .optional("mission_duration_s", &mission_duration_s_)
      .optional("exit_on_end", &exit_on_end_)
      .optional("truth_max_age_s", &truth_max_age_s_);
  base_frame_[0] = "ground/base_link";
  base_frame_[1] = "aerial/base_link";
  p.optional("ground/base_frame", &base_frame_[0]).optional("aerial/base_frame", &base_frame_[1]);
  std::string sim_node;
  p.optional("sim_node", &sim_node);
  std::optional<ParamReader> sim;
  if (!sim_node.empty()) sim.emplace(ros::NodeHandle(sim_node));
  for (int r = 0; r < kNumEvalRobots; ++r) {
    CoverageSensor& s = c.coverage.sensor[r];
    const std::string k = std::string(evalRobotName(static_cast<EvalRobot>(r))) + "/";
    std::vector<double> offset{s.offset_B_m.x(), s.offset_B_m.y(), s.offset_B_m.z()};
    // The simulated robot's fan, read from the simulator's own parameters where the launch
    // names its node (sim_node, sim_mission.launch): one statement of each sensor. Its rays keep
    // their density per degree.
    const double fov_deg = s.vertical_fov_deg;
    if (sim) {
      sim->optional(k + "lidar/vertical_fov_deg", &s.vertical_fov_deg)
          .optional(k + "lidar/vertical_center_deg", &s.vertical_center_deg);
    }
    if (s.vertical_fov_deg != fov_deg && std::isfinite(s.vertical_fov_deg) && fov_deg > 0.0) {
      s.rays_vertical = std::max(
          1, static_cast<int>(std::lround(s.rays_vertical * s.vertical_fov_deg / fov_deg)));
    }
    p.optional(k + "sensor_offset_m", &offset)
        .optional(k + "max_range_m", &s.max_range_m)
        .optional(k + "vertical_fov_deg", &s.vertical_fov_deg)
        .optional(k + "vertical_center_deg", &s.vertical_center_deg)
        .optional(k + "horizontal_fov_deg", &s.horizontal_fov_deg)
        .optional(k + "rays_vertical", &s.rays_vertical)
        .optional(k + "rays_horizontal", &s.rays_horizontal);
    if (offset.size() != 3)
      throw ConfigError(k + "sensor_offset_m", "must have 3 values [x, y, z]");
    s.offset_B_m = Vec3d(offset[0], offset[1], offset[2]);
  }
  p.optional("topics/ground_zone", &topics_.ground_zone)
      .optional("topics/aerial_zone", &topics_.aerial_zone)
      .optional("topics/ground_handoff_log", &topics_.ground_handoff_log)
      .optional("topics/aerial_handoff_log", &topics_.aerial_handoff_log)
      .optional("topics/tsdf_blocks", &topics_.tsdf_blocks)
      .optional("topics/unified_graph", &topics_.unified_graph)
      .optional("topics/ground_graph", &topics_.ground_graph)
      .optional("topics/aerial_graph", &topics_.aerial_graph)
      .optional("topics/ground_status", &topics_.ground_status)
      .optional("topics/aerial_status", &topics_.aerial_status)
      .optional("topics/sim_status", &topics_.sim_status)
      .optional("topics/ground_truth_pose", &topics_.ground_truth_pose)
      .optional("topics/aerial_truth_pose", &topics_.aerial_truth_pose);
  check(mission_duration_s_, GE, 0.0, "mission_duration_s");
  check(truth_max_age_s_, GT, 0.0, "truth_max_age_s");
  checkNotEmpty(report_dir_, "report_dir");
  p.rejectUnknown();
  const ros::WallTime t0 = ros::WallTime::now();
  eval_ = std::make_unique<MissionEvaluation>(c);
  ROS_INFO(
      "mission_evaluator: world '%s' ready in %.1f s: %.1f m^3 free, %.1f m^3 beyond the "
      "barrier, %zu barrier points; report to '%s'",
      eval_->world().info().name.c_str(), (ros::WallTime::now() - t0).toSec(),
      eval_->coverage().grid().freeVolumeM3(), eval_->coverage().grid().beyondVolumeM3(),
      eval_->metrics().barrier().size(), report_dir_.c_str());

  const std::string map_frame = c.map_frame;
  reader_ = std::make_unique<MissionMessageReader>(
      eval_.get(), topics_, [this, map_frame](const std::string& frame, const ros::Time& stamp) {
        if (frame.empty() || frame == map_frame) {
          return std::optional<Transform>(Transform::Identity());
        }
        return lookup(frame, stamp);
      });
  // Every topic the reader reads, as whatever type it carries: one of the wrong type is noted in
  // the report, not refused by the subscription unseen.
  for (const std::string& topic : reader_->topicsRead()) {
    subs_.push_back(nh.subscribe<topic_tools::ShapeShifter>(
        topic, 20, [this, topic](const topic_tools::ShapeShifter::ConstPtr& m) {
          reader_->read(topic, *m, ros::Time::now().toSec());
        }));
  }
  for (int r = 0; r < kNumEvalRobots; ++r) {
    subs_.push_back(nh.subscribe<geometry_msgs::PoseStamped>(
        r == 0 ? topics_.ground_truth_pose : topics_.aerial_truth_pose, 10,
        [this, r](const geometry_msgs::PoseStamped::ConstPtr& m) {
          truth_[r] = *m;
          // The mission starts with the first true pose, not with the first coverage sample
          // (a 1 s timer that a loaded machine fires late).
          if (!m->header.stamp.isZero()) eval_->metrics().observeTime(m->header.stamp.toSec());
        }));
  }
  srv_ = pnh.advertiseService("write_report", &MissionEvaluatorNode::writeReportSrv, this);
  summary_pub_ = pnh.advertise<std_msgs::String>("summary", 1, true);
  diag_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>(topics_.evaluator_diagnostics, 5);
  timer_ = nh.createTimer(ros::Duration(std::max(0.05, c.coverage.min_update_period_s)),
                          &MissionEvaluatorNode::sample, this);
  cpu_timer_ = nh.createWallTimer(ros::WallDuration(2.0), &MissionEvaluatorNode::pollCpu, this);
}

MissionEvaluatorNode::~MissionEvaluatorNode() {
  if (!written_ || !ended_) {
    std::string message;
    writeReport(&message);
    std::cout << "mission_evaluator: " << message << std::endl;
  }
}

std::optional<Transform> MissionEvaluatorNode::lookup(const std::string& frame,
                                                      const ros::Time& stamp) {
  const std::string& map = eval_->config().map_frame;
  try {
    return tf2::transformToEigen(tf_buffer_.lookupTransform(map, frame, stamp));
  } catch (const tf2::TransformException&) {
  }
  try {  // the latest one, for static or slow frames
    return tf2::transformToEigen(tf_buffer_.lookupTransform(map, frame, ros::Time(0)));
  } catch (const tf2::TransformException&) {
    return std::nullopt;
  }
}

std::optional<Transform> MissionEvaluatorNode::pose(EvalRobot r, const ros::Time& now) {
  const int i = static_cast<int>(r);
  if (truth_[i] && std::abs((now - truth_[i]->header.stamp).toSec()) <= truth_max_age_s_) {
    const Transform T = poseToTransform(truth_[i]->pose);
    if (T.matrix().allFinite()) return T;
  }
  try {
    const auto ts =
        tf_buffer_.lookupTransform(eval_->config().map_frame, base_frame_[i], ros::Time(0));
    if (std::abs((now - ts.header.stamp).toSec()) > truth_max_age_s_) return std::nullopt;
    return tf2::transformToEigen(ts);
  } catch (const tf2::TransformException&) {
    return std::nullopt;
  }
}

void MissionEvaluatorNode::sample(const ros::TimerEvent&) {
  const ros::Time now = ros::Time::now();
  if (now.isZero() || ended_) return;
  if (sim_start_.isZero()) {
    sim_start_ = now;
    wall_start_ = ros::WallTime::now();
  }
  for (int r = 0; r < kNumEvalRobots; ++r) {
    if (const auto T = pose(static_cast<EvalRobot>(r), now)) {
      eval_->onPose(static_cast<EvalRobot>(r), now.toSec(), *T);
    }
  }
  if (mission_duration_s_ > 0.0 && (now - sim_start_).toSec() >= mission_duration_s_) {
    ended_ = true;
    std::string message;
    writeReport(&message);
    ROS_INFO("mission_evaluator: mission time %.0f s reached; %s", mission_duration_s_,
             message.c_str());
    if (exit_on_end_) ros::shutdown();
  }
}

void MissionEvaluatorNode::pollCpu(const ros::WallTimerEvent&) {
  const ros::WallTime wall = ros::WallTime::now();
  const ros::Time sim = ros::Time::now();
  // The window starts with the mission (sim time running), not with the nodes' start-up.
  std::vector<std::string> nodes;
  if (sim.isZero() || !ros::master::getNodes(nodes)) return;
  for (const std::string& n : nodes) {
    auto [it, inserted] = cpu_.emplace(n, CpuWatch());
    CpuWatch& w = it->second;
    if (inserted) w.pid = n == ros::this_node::getName() ? static_cast<int>(getpid()) : nodePid(n);
    if (w.pid < 0) continue;
    const double cpu = processCpuS(w.pid);
    if (!std::isfinite(cpu)) continue;
    if (std::isnan(w.cpu0_s)) {
      w.cpu0_s = cpu;
      w.wall0 = wall;
      w.sim0 = sim;
    }
    w.cpu_s = cpu;
    w.wall = wall;
    w.sim = sim;
  }
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = sim;
  diagnostic_msgs::DiagnosticStatus s;
  s.name = "mission_evaluator";
  s.hardware_id = eval_->world().info().name;
  const double rtf = sim_start_.isZero() ? kNoValue
                                         : (sim - sim_start_).toSec() /
                                               std::max(1e-6, (wall - wall_start_).toSec());
  addValue(&s, "realtime_factor", rtf);
  const auto records = cpuRecords();
  double wall_s = 0.0, sim_s = 0.0;
  for (const auto& c : records) {
    addValue(&s, "cpu_s " + c.node, c.cpu_s);
    wall_s = std::max(wall_s, c.wall_s);
    sim_s = std::max(sim_s, c.sim_s);
  }
  addValue(&s, "wall_s", wall_s);
  addValue(&s, "sim_s", sim_s);
  s.message = "coverage " + std::to_string(eval_->coverage().combinedM3()) + " m^3";
  array.status.push_back(s);
  diag_pub_.publish(array);
}

std::vector<NodeCpuRecord> MissionEvaluatorNode::cpuRecords() const {
  std::vector<NodeCpuRecord> out;
  for (const auto& [name, w] : cpu_) {
    if (std::isnan(w.cpu0_s)) continue;
    out.push_back({name, w.cpu_s - w.cpu0_s, (w.wall - w.wall0).toSec(), (w.sim - w.sim0).toSec()});
  }
  return out;
}

bool MissionEvaluatorNode::writeReport(std::string* message) {
  if (!sim_start_.isZero()) {
    const double wall = (ros::WallTime::now() - wall_start_).toSec();
    if (wall > 0.0) eval_->setRealtimeFactor((ros::Time::now() - sim_start_).toSec() / wall);
  }
  const auto cpu = cpuRecords();
  if (!cpu.empty()) eval_->setNodeCpu(cpu);
  try {
    eval_->writeReport(report_dir_);
  } catch (const std::exception& e) {
    *message = std::string("report not written: ") + e.what();
    ROS_ERROR("mission_evaluator: %s", message->c_str());
    return false;
  }
  written_ = true;
  const MissionSummary s = eval_->summary();
  std::ostringstream o;
  o << "report in " << report_dir_ << ": deployment "
    << (s.deployed ? std::to_string(s.distance_to_barrier_m) + " m from the barrier" : "none")
    << ", coverage ground " << s.ground_m3 << " m^3, aerial " << s.aerial_m3
    << " m^3, beyond the barrier " << 100.0 * s.beyond_barrier_fraction << " %, stuck "
    << (s.ground_stuck ? "yes" : "no") << ", falls " << s.fall_events.size();
  *message = o.str();
  std_msgs::String msg;
  msg.data = metricsJson(s);
  if (ros::ok()) summary_pub_.publish(msg);
  return true;
}

bool MissionEvaluatorNode::writeReportSrv(std_srvs::Trigger::Request&,
                                          std_srvs::Trigger::Response& res) {
  res.success = writeReport(&res.message);
  return true;
}

}  // namespace me
