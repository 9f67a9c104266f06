// MissionEvaluation: the mission's messages (zones, handoff logs, TSDF blocks, graphs, planner
// status, diagnostics, poses) → the ROS-free evaluation core. Shared by mission_evaluator_node and
// replay_eval.
#include "marsupial_explorer/ros/mission_evaluator_node.h"

#include "marsupial_explorer/ros/diagnostics.h"
#include "marsupial_explorer/sim/robot_model.h"

#include <cmath>
#include <cstdlib>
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
