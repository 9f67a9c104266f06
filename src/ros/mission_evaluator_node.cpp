// MissionEvaluation (mission messages → the ROS-free evaluation core) and MissionEvaluatorNode.
#include "marsupial_explorer/ros/mission_evaluator_node.h"

#include "marsupial_explorer/ros/diagnostics.h"
#include "marsupial_explorer/ros/param_reader.h"
#include "marsupial_explorer/sim/robot_model.h"

#include <ros/master.h>
#include <ros/network.h>
#include <ros/this_node.h>
#include <tf2_eigen/tf2_eigen.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

namespace me {
namespace {

// A message stamped 0 (a publisher that left the header empty) counts at its arrival: a zero
// stamp would otherwise set the mission's start to t = 0 and every relative time with it.
double stampOrNow(const ros::Time& stamp) {
  return (stamp.isZero() ? ros::Time::now() : stamp).toSec();
}

std::string valueOf(const diagnostic_msgs::DiagnosticStatus& s, const std::string& key) {
  for (const auto& kv : s.values) {
    if (kv.key == key) return kv.value;
  }
  return {};
}

/// The number in `text`, or NaN when it is not one ("unknown on the aerial side").
double numberOf(const std::string& text) {
  if (text.empty()) return kNoValue;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return end && *end == '\0' && std::isfinite(v) ? v : kNoValue;
}

Vec3d toVec(const geometry_msgs::Point& p) { return Vec3d(p.x, p.y, p.z); }

}  // namespace

MissionEvaluation::MissionEvaluation(const Config& config) : config_(config) {
  world_ = World::fromYamlFile(resolveWorldFile(config_.world, config_.worlds_dir));
  reach_ =
      Reachability(RobotModel::husky().reachabilityConfig()).compute(world_, world_.info().start_W);
  if (!reach_.start_valid) {
    throw std::runtime_error("world '" + config_.world +
                             "': the ground robot's start is not drivable");
  }
  grid_ = std::make_unique<FreeSpaceGrid>(world_, reach_, config_.grid);
  coverage_ = std::make_unique<CoverageTracker>(world_, *grid_, config_.coverage);
  metrics_ = std::make_unique<MissionMetrics>(reach_, *grid_, config_.metrics);
  report_ = std::make_unique<ReportWriter>(world_, config_.report);
  metrics_->setWorldName(world_.info().name);
}

void MissionEvaluation::onPose(EvalRobot r, double t_s, const Transform& T_map_B) {
  if (!std::isfinite(t_s) || !T_map_B.matrix().allFinite()) {
    metrics_->note("non-finite robot poses were dropped");
    return;
  }
  t_last_ = t_s;
  metrics_->observeTime(t_s);
  const Vec3d p = T_map_B.translation();
  if (r == EvalRobot::kGround) {
    ground_p_ = p;
  } else if (!aerial_flying_ && ground_p_ &&
             (p - *ground_p_).norm() > config_.takeoff_separation_m) {
    aerial_flying_ = true;
  }
  // While it rides on the ground robot the aerial robot is cargo: its sensor does not explore.
  if (r == EvalRobot::kAerial && !aerial_flying_) return;
  coverage_->update(r, t_s, T_map_B);
}

void MissionEvaluation::onDeploymentZone(const marsupial_explorer::DeploymentZone& z,
                                         const Transform& T_map_frame) {
  DeploymentRecord d;
  d.t_s = stampOrNow(z.header.stamp);
  d.id = z.id;
  d.p_W = T_map_frame * toVec(z.pose.position);
  d.path_confidence = z.path_confidence;
  d.reason = z.reason;
  metrics_->addDeployment(d);
}

void MissionEvaluation::onAerialDeploymentZone(const marsupial_explorer::DeploymentZone& z) {
  aerial_zone_bytes_ = ros::serialization::serializationLength(z);
  if (unified_bytes_ > 0) {
    // HandoffGraph request = id (8 B) + graph + zone: what crossed, as the aerial side received it.
    metrics_->setPayloadEstimate(8.0 + unified_bytes_ + aerial_zone_bytes_,
                                 "aerial unified_graph + deployment_zone");
  }
}

void MissionEvaluation::onHandoffLog(const diagnostic_msgs::DiagnosticArray& log) {
  for (const auto& s : log.status) {
    HandoffRecord r;
    r.t_s = stampOrNow(log.header.stamp);
    r.id = std::strtoull(valueOf(s, "id").c_str(), nullptr, 10);
    r.outcome = valueOf(s, "outcome");
    r.payload_bytes = numberOf(valueOf(s, "payload_bytes"));
    r.map_bytes = numberOf(valueOf(s, "map_bytes"));
    if (!(r.map_bytes > 0.0)) r.map_bytes = kNoValue;
    r.message = s.message;
    metrics_->addHandoff(r);
  }
}

#ifdef ME_HAVE_HANDOFF_LOG_MSG
void MissionEvaluation::onHandoffLog(const marsupial_explorer::HandoffLog& log) {
  using marsupial_explorer::HandoffLog;
  HandoffRecord r;
  r.t_s = stampOrNow(log.header.stamp);
  r.id = log.id;
  switch (log.outcome) {
    case HandoffLog::ACCEPTED:
      r.outcome = "accepted";
      break;
    case HandoffLog::REFUSED:
      r.outcome = "refused";
      break;
    case HandoffLog::REPEATED:
      r.outcome = "repeated";
      break;
    case HandoffLog::GAVE_UP:
      r.outcome = "gave up";
      break;
    default:
      r.outcome = "outcome " + std::to_string(log.outcome);
  }
  r.payload_bytes = static_cast<double>(log.payload_bytes);
  r.map_bytes = log.map_bytes > 0 ? static_cast<double>(log.map_bytes) : kNoValue;
  r.message = log.side + ": " + log.reason;
  metrics_->addHandoff(r);
}
#endif

void MissionEvaluation::onTsdfBlocks(const marsupial_explorer::VoxelBlockArray& msg) {
  if (msg.full_map) {
    block_bytes_.clear();
    block_bytes_sum_ = 0;
  }
  for (const auto& b : msg.blocks) {
    const auto key = std::make_tuple(b.index_x, b.index_y, b.index_z);
    auto [it, inserted] = block_bytes_.emplace(key, 0);
    block_bytes_sum_ -= it->second;
    it->second = b.data.size();
    block_bytes_sum_ += it->second;
  }
  // The same measure as HandoffLog.map_bytes: the voxel data of every block of the map.
  metrics_->setMapBytes(static_cast<double>(block_bytes_sum_), "tsdf_blocks voxel data");
}

void MissionEvaluation::onUnifiedGraph(const marsupial_explorer::NavigationGraph& g,
                                       const Transform& T_map_frame) {
  unified_bytes_ = ros::serialization::serializationLength(g);
  if (aerial_zone_bytes_ > 0) {
    metrics_->setPayloadEstimate(8.0 + unified_bytes_ + aerial_zone_bytes_,
                                 "aerial unified_graph + deployment_zone");
  }
  // The graph reached the aerial robot: from now on its flight counts.
  aerial_flying_ = true;
  unified_points_.clear();
  for (const auto& n : g.nodes)
    unified_points_.push_back({T_map_frame * toVec(n.position), n.is_frontier != 0});
  updateGraphs();
}

void MissionEvaluation::onGraph(EvalRobot r, const marsupial_explorer::NavigationGraph& g,
                                const Transform& T_map_frame) {
  auto& pts = graph_points_[static_cast<int>(r)];
  pts.clear();
  for (const auto& n : g.nodes)
    pts.push_back({T_map_frame * toVec(n.position), n.is_frontier != 0});
  updateGraphs();
}

void MissionEvaluation::updateGraphs() {
  metrics_->setGraph(EvalRobot::kGround, graph_points_[0]);
  std::vector<GraphPoint> aerial = graph_points_[1];
  aerial.insert(aerial.end(), unified_points_.begin(), unified_points_.end());
  metrics_->setGraph(EvalRobot::kAerial, aerial);
}

void MissionEvaluation::onPlannerStatus(EvalRobot r, double t_s, const std::string& text) {
  metrics_->addPlannerStatus(r, t_s, text);
}

void MissionEvaluation::onDiagnostics(const diagnostic_msgs::DiagnosticArray& a) {
  const double t = stampOrNow(a.header.stamp);
  std::vector<NodeCpuRecord> cpu;
  for (const auto& s : a.status) {
    if (s.name == "mission_sim: ground") {
      const std::string stuck = valueOf(s, "stuck");
      metrics_->addSimStatus(t, "ground: " + s.message, stuck.empty() ? -1 : stuck == "true",
                             valueOf(s, "fall") == "true");
    } else if (s.name == "mission_sim: aerial") {
      if (valueOf(s, "flying") == "true") aerial_flying_ = true;
      metrics_->addSimStatus(t, "aerial: " + s.message, 0);
    } else if (s.name == "mission_sim: clock") {
      const double rtf = numberOf(valueOf(s, "realtime_factor_overall"));
      if (std::isfinite(rtf)) metrics_->setRealtimeFactor(rtf);
    } else if (s.name == "mission_evaluator") {
      // The live evaluator's own record (replay of a bag that recorded /diagnostics).
      const double rtf = numberOf(valueOf(s, "realtime_factor"));
      if (std::isfinite(rtf)) metrics_->setRealtimeFactor(rtf);
      for (const auto& kv : s.values) {
        if (kv.key.rfind("cpu_s ", 0) != 0) continue;
        NodeCpuRecord c;
        c.node = kv.key.substr(6);
        c.cpu_s = numberOf(kv.value);
        c.wall_s = numberOf(valueOf(s, "wall_s"));
        c.sim_s = numberOf(valueOf(s, "sim_s"));
        cpu.push_back(c);
      }
    }
  }
  if (!cpu.empty()) metrics_->setNodeCpu(cpu);
}

std::vector<std::string> MissionEvaluation::writeReport(const std::string& dir) const {
  return report_->write(dir, *metrics_, *coverage_);
}

}  // namespace me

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

/// User + system CPU time of a process [s], NaN if it cannot be read.
double processCpuS(int pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(f, line)) return kNoValue;
  // Fields after the command name (which may hold spaces) in parentheses.
  const auto close = line.rfind(')');
  if (close == std::string::npos) return kNoValue;
  std::istringstream in(line.substr(close + 2));
  std::string field;
  double utime = kNoValue, stime = kNoValue;
  for (int i = 3; in >> field; ++i) {
    if (i == 14) utime = std::atof(field.c_str());
    if (i == 15) {
      stime = std::atof(field.c_str());
      break;
    }
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

/// The pid of a ROS node (its XML-RPC getPid), -1 when it cannot be asked.
int nodePid(const std::string& node) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, false)) return -1;
  std::string host;
  std::uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return -1;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue req, res;
  req[0] = ros::this_node::getName();
  if (!client.execute("getPid", req, res) || res.getType() != XmlRpc::XmlRpcValue::TypeArray ||
      res.size() < 3 || res[2].getType() != XmlRpc::XmlRpcValue::TypeInt) {
    return -1;
  }
  return static_cast<int>(res[2]);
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
  for (int r = 0; r < kNumEvalRobots; ++r) {
    CoverageSensor& s = c.coverage.sensor[r];
    const std::string k = std::string(evalRobotName(static_cast<EvalRobot>(r))) + "/";
    std::vector<double> offset{s.offset_B_m.x(), s.offset_B_m.y(), s.offset_B_m.z()};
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
  p.warnUnknown();
  const ros::WallTime t0 = ros::WallTime::now();
  eval_ = std::make_unique<MissionEvaluation>(c);
  ROS_INFO(
      "mission_evaluator: world '%s' ready in %.1f s: %.1f m^3 free, %.1f m^3 beyond the "
      "barrier, %zu barrier points; report to '%s'",
      eval_->world().info().name.c_str(), (ros::WallTime::now() - t0).toSec(),
      eval_->coverage().grid().freeVolumeM3(), eval_->coverage().grid().beyondVolumeM3(),
      eval_->metrics().barrier().size(), report_dir_.c_str());

  const std::string map_frame = c.map_frame;
  auto inMap = [this, map_frame](const std::string& frame, const ros::Time& stamp) {
    if (frame.empty() || frame == map_frame) return std::optional<Transform>(Transform::Identity());
    return lookup(frame, stamp);
  };
  subs_.push_back(nh.subscribe<marsupial_explorer::DeploymentZone>(
      topics_.ground_zone, 10,
      [this, inMap](const marsupial_explorer::DeploymentZone::ConstPtr& z) {
        const auto T = inMap(z->header.frame_id, z->header.stamp);
        if (!T) {
          eval_->metrics().note("a deployment zone in an unknown frame was dropped");
          return;
        }
        eval_->onDeploymentZone(*z, *T);
      }));
  subs_.push_back(nh.subscribe<marsupial_explorer::DeploymentZone>(
      topics_.aerial_zone, 10, [this](const marsupial_explorer::DeploymentZone::ConstPtr& z) {
        eval_->onAerialDeploymentZone(*z);
      }));
  for (const std::string* t : {&topics_.ground_handoff_log, &topics_.aerial_handoff_log}) {
    subs_.push_back(nh.subscribe<topic_tools::ShapeShifter>(
        *t, 20, [this](const topic_tools::ShapeShifter::ConstPtr& m) { onHandoffLog(m); }));
  }
  subs_.push_back(nh.subscribe<marsupial_explorer::VoxelBlockArray>(
      topics_.tsdf_blocks, 10,
      [this](const marsupial_explorer::VoxelBlockArray::ConstPtr& b) { eval_->onTsdfBlocks(*b); }));
  subs_.push_back(nh.subscribe<marsupial_explorer::NavigationGraph>(
      topics_.unified_graph, 2,
      [this, inMap](const marsupial_explorer::NavigationGraph::ConstPtr& g) {
        const auto T = inMap(g->header.frame_id, g->header.stamp);
        eval_->onUnifiedGraph(*g, T ? *T : Transform::Identity());
        if (!T) eval_->metrics().note("the unified graph's frame was not in TF: drawn as given");
      }));
  for (int r = 0; r < kNumEvalRobots; ++r) {
    const auto robot = static_cast<EvalRobot>(r);
    subs_.push_back(nh.subscribe<marsupial_explorer::NavigationGraph>(
        r == 0 ? topics_.ground_graph : topics_.aerial_graph, 2,
        [this, robot, inMap](const marsupial_explorer::NavigationGraph::ConstPtr& g) {
          const auto T = inMap(g->header.frame_id, g->header.stamp);
          if (T) eval_->onGraph(robot, *g, *T);
        }));
    subs_.push_back(nh.subscribe<std_msgs::String>(
        r == 0 ? topics_.ground_status : topics_.aerial_status, 10,
        [this, robot](const std_msgs::String::ConstPtr& s) {
          eval_->onPlannerStatus(robot, ros::Time::now().toSec(), s->data);
        }));
    subs_.push_back(nh.subscribe<geometry_msgs::PoseStamped>(
        r == 0 ? topics_.ground_truth_pose : topics_.aerial_truth_pose, 10,
        [this, r](const geometry_msgs::PoseStamped::ConstPtr& m) { truth_[r] = *m; }));
  }
  subs_.push_back(nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      topics_.sim_status, 10,
      [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& a) { eval_->onDiagnostics(*a); }));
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

void MissionEvaluatorNode::onHandoffLog(const topic_tools::ShapeShifter::ConstPtr& m) {
  const std::string& type = m->getDataType();
  if (type == "diagnostic_msgs/DiagnosticArray") {
    eval_->onHandoffLog(*m->instantiate<diagnostic_msgs::DiagnosticArray>());
#ifdef ME_HAVE_HANDOFF_LOG_MSG
  } else if (type == "marsupial_explorer/HandoffLog") {
    eval_->onHandoffLog(*m->instantiate<marsupial_explorer::HandoffLog>());
#endif
  } else if (handoff_type_warnings_++ == 0) {
    ROS_WARN("mission_evaluator: handoff_log of type '%s' is not read", type.c_str());
    eval_->metrics().note("handoff_log messages of type " + type + " were not read");
  }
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
  msg.data = metricsToJson(s).dump();
  if (ros::ok()) summary_pub_.publish(msg);
  return true;
}

bool MissionEvaluatorNode::writeReportSrv(std_srvs::Trigger::Request&,
                                          std_srvs::Trigger::Response& res) {
  res.success = writeReport(&res.message);
  return true;
}

}  // namespace me
