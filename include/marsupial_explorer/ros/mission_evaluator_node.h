// The mission evaluator (docs/mission_evaluator.md): MissionEvaluation turns the mission's messages
// (zones, handoff log, TSDF blocks, graphs, status, poses) into the ROS-free evaluation core
// (CoverageTracker, MissionMetrics, ReportWriter), for the live node and for replay_eval on a bag
// alike; MissionEvaluatorNode subscribes, samples the robots' poses in sim time, measures the
// nodes' CPU time from /proc and writes the report directory on shutdown, on `~write_report` and at
// `mission_duration_s`. Not thread-safe (one spinner).
#pragma once

#include "marsupial_explorer/evaluation/coverage_tracker.h"
#include "marsupial_explorer/evaluation/free_space_grid.h"
#include "marsupial_explorer/evaluation/mission_metrics.h"
#include "marsupial_explorer/evaluation/report_writer.h"
#include "marsupial_explorer/sim/reachability.h"
#include "marsupial_explorer/sim/world.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <marsupial_explorer/DeploymentZone.h>
#include <marsupial_explorer/NavigationGraph.h>
#include <marsupial_explorer/VoxelBlockArray.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <topic_tools/shape_shifter.h>

#include <marsupial_explorer/HandoffLog.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace me {

class MissionMessageReader;

/// Topic names, shared by the node (defaults of its parameters) and replay_eval.
struct MissionTopics {
  std::string ground_zone = "/ground/deployment_zone";
  std::string aerial_zone = "/aerial/deployment_zone";
  std::string ground_handoff_log = "/ground/handoff_log";
  std::string aerial_handoff_log = "/aerial/handoff_log";
  std::string tsdf_blocks = "/ground/tsdf_blocks";
  std::string unified_graph = "/aerial/unified_graph";
  std::string ground_graph = "/ground/local_graph";
  std::string aerial_graph = "/aerial/local_graph";
  std::string ground_status = "/ground/status";
  std::string aerial_status = "/aerial/status";
  std::string sim_status = "/mission_sim/status";
  std::string ground_truth_pose = "/ground_truth/pose";
  std::string aerial_truth_pose = "/ground_truth/aerial_pose";
  std::string evaluator_diagnostics = "/diagnostics";
};

class MissionEvaluation {
 public:
  struct Config {
    std::string world;       //!< name of config/worlds/ or a YAML path
    std::string worlds_dir;  //!< where names are looked up
    std::string map_frame = "map";
    FreeSpaceGrid::Config grid;
    CoverageTracker::Config coverage;
    MissionMetrics::Config metrics;
    ReportWriter::Config report;
    //! The aerial robot counts as flying (its sensor explores) once it is this far from the
    //! ground robot, a handoff was accepted or the simulator says it flies [m].
    double takeoff_separation_m = 1.0;
  };

  /// Loads the world and computes the ground truth (reachability, free-space grid): a few
  /// seconds. Throws std::runtime_error / ConfigError with the reason.
  explicit MissionEvaluation(const Config& config);

  const Config& config() const { return config_; }
  const World& world() const { return world_; }
  MissionMetrics& metrics() { return *metrics_; }
  const CoverageTracker& coverage() const { return *coverage_; }

  /// A robot's base pose in the map frame at sim time t.
  void onPose(EvalRobot r, double t_s, const Transform& T_map_B);
  /// `T_map_frame`: the message frame in map (identity when it is the map frame).
  void onDeploymentZone(const marsupial_explorer::DeploymentZone& zone,
                        const Transform& T_map_frame);
  void onAerialDeploymentZone(const marsupial_explorer::DeploymentZone& zone);
  void onHandoffLog(const marsupial_explorer::HandoffLog& log);
  void onTsdfBlocks(const marsupial_explorer::VoxelBlockArray& blocks);
  void onUnifiedGraph(const marsupial_explorer::NavigationGraph& graph,
                      const Transform& T_map_frame);
  void onGraph(EvalRobot r, const marsupial_explorer::NavigationGraph& graph,
               const Transform& T_map_frame);
  void onPlannerStatus(EvalRobot r, double t_s, const std::string& text);
  /// mission_sim/status (mission_sim_node's DiagnosticArray), and the evaluator's own records
  /// (CPU time, real-time factor) when replaying a bag that holds them.
  void onDiagnostics(const diagnostic_msgs::DiagnosticArray& array);
  void setNodeCpu(std::vector<NodeCpuRecord> cpu) { metrics_->setNodeCpu(std::move(cpu)); }
  void setRealtimeFactor(double rtf) { metrics_->setRealtimeFactor(rtf); }

  bool aerialFlying() const { return aerial_flying_; }
  double lastTime() const { return t_last_; }
  std::vector<std::string> writeReport(const std::string& dir) const;
  MissionSummary summary() const { return metrics_->summarize(*coverage_); }

 private:
  Config config_;
  World world_;
  ReachabilityMap reach_;
  std::unique_ptr<FreeSpaceGrid> grid_;
  std::unique_ptr<CoverageTracker> coverage_;
  std::unique_ptr<MissionMetrics> metrics_;
  std::unique_ptr<ReportWriter> report_;
  bool aerial_flying_ = false;
  std::optional<Vec3d> ground_p_;
  double t_last_ = kNoValue;
  std::map<std::tuple<int, int, int>, std::size_t> block_bytes_;
  std::size_t block_bytes_sum_ = 0;
  std::size_t unified_bytes_ = 0, aerial_zone_bytes_ = 0;
  std::vector<GraphPoint> unified_points_;
  std::vector<GraphPoint> graph_points_[kNumEvalRobots];
  void updateGraphs();
};

class MissionEvaluatorNode {
 public:
  MissionEvaluatorNode(ros::NodeHandle& nh, ros::NodeHandle& nh_private);
  ~MissionEvaluatorNode();

 private:
  struct CpuWatch {
    int pid = -1;
    double cpu0_s = kNoValue, cpu_s = kNoValue;
    ros::WallTime wall0, wall;
    ros::Time sim0, sim;
  };
  void sample(const ros::TimerEvent&);
  void pollCpu(const ros::WallTimerEvent&);
  bool writeReportSrv(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  bool writeReport(std::string* message);
  std::optional<Transform> lookup(const std::string& frame, const ros::Time& stamp);
  std::optional<Transform> pose(EvalRobot r, const ros::Time& now);
  std::vector<NodeCpuRecord> cpuRecords() const;

  std::unique_ptr<MissionEvaluation> eval_;
  std::unique_ptr<MissionMessageReader> reader_;  //!< the topics' messages into eval_
  MissionTopics topics_;
  std::string report_dir_;
  std::string base_frame_[kNumEvalRobots];
  double mission_duration_s_ = 0.0;
  bool exit_on_end_ = true;
  double truth_max_age_s_ = 1.0;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  std::vector<ros::Subscriber> subs_;
  ros::ServiceServer srv_;
  ros::Publisher summary_pub_, diag_pub_;
  ros::Timer timer_;
  ros::WallTimer cpu_timer_;
  std::optional<geometry_msgs::PoseStamped> truth_[kNumEvalRobots];
  ros::Time sim_start_;
  ros::WallTime wall_start_;
  std::map<std::string, CpuWatch> cpu_;
  bool ended_ = false, written_ = false;
};

}  // namespace me
