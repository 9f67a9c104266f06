// The mission's figures against ground truth, from what the robots and the simulator report:
// where and when a deployment zone was declared and its distance to the true barrier (the
// ground-reachable floors from which an aerial deployment is needed), whether the ground robot got
// stuck, the handoff payload against the map's bytes, per-node CPU time and the real-time factor;
// summarize() adds the coverage and toJson() writes metrics.json. Not thread-safe.
#pragma once

#include "marsupial_explorer/evaluation/coverage_tracker.h"
#include "marsupial_explorer/sim/reachability.h"

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace me {

constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

struct DeploymentRecord {
  double t_s = 0.0;  //!< sim time of the first declaration [s]
  std::uint64_t id = 0;
  Vec3d p_W = Vec3d::Zero();  //!< zone position in the world frame [m]
  double path_confidence = kNoValue;
  std::string reason;
};

struct HandoffRecord {
  double t_s = 0.0;
  std::uint64_t id = 0;
  std::string outcome;              //!< accepted, refused, repeated, …
  double payload_bytes = kNoValue;  //!< NaN: not given
  double map_bytes = kNoValue;      //!< NaN: not given (the aerial side does not know it)
  std::string message;
};

struct StatusRecord {
  double t_s = 0.0;
  std::string source;  //!< "sim", "ground", "aerial"
  std::string text;
};

struct NodeCpuRecord {
  std::string node;
  double cpu_s = kNoValue;   //!< user + system CPU time over the measured window [s]
  double wall_s = kNoValue;  //!< length of that window [s]
  double sim_s = kNoValue;   //!< sim time over the same window [s]
};

struct GraphPoint {
  Vec3d p_W = Vec3d::Zero();
  bool frontier = false;
};

/// Everything metrics.json and report.md state.
struct MissionSummary {
  std::string world;
  double start_s = kNoValue, end_s = kNoValue, duration_s = kNoValue;
  // Deployment (the first zone declared).
  bool deployed = false;
  std::size_t zones = 0;
  DeploymentRecord deployment;
  double deployment_time_s = kNoValue;  //!< after the mission start [s]
  double distance_to_barrier_m = kNoValue;
  Vec3d nearest_barrier_W = Vec3d::Constant(kNoValue);
  // Handoff.
  bool handoff_accepted = false;
  double handoff_time_s = kNoValue;
  double payload_bytes = kNoValue, map_bytes = kNoValue, payload_to_map_ratio = kNoValue;
  std::string payload_source, map_source;
  // Coverage [m³].
  double voxel_size_m = kNoValue;
  double free_m3 = kNoValue, beyond_m3 = kNoValue;
  double ground_m3 = kNoValue, aerial_m3 = kNoValue, combined_m3 = kNoValue;
  double combined_to_ground_ratio = kNoValue;
  double beyond_aerial_m3 = kNoValue, beyond_barrier_fraction = kNoValue;
  int deployment_region = -1;  //!< region beyond the barrier nearest the deployment zone
  double deployment_region_m3 = kNoValue, deployment_region_fraction = kNoValue;
  // Robots.
  bool ground_stuck = false;
  std::vector<StatusRecord> stuck_events;
  //! drives over a drop the simulator refused (a real robot would have fallen): never a stuck
  std::vector<StatusRecord> fall_events;
  double ground_distance_m = 0.0, aerial_distance_m = 0.0;
  // Computation.
  std::vector<NodeCpuRecord> node_cpu;
  double realtime_factor = kNoValue;
  std::vector<std::string> notes;  //!< data that was missing or dropped, said once each
};

class MissionMetrics {
 public:
  struct Config {
    double same_level_dz_m = 1.5;  //!< barrier points this close in z count as the zone's level [m]
    double region_search_m = 3.0;  //!< the deployment's region: nearest beyond voxel within [m]
    void validate() const;
  };

  /// `reach` (the ground robot's, from its start) must outlive this object. The true barrier is
  /// the part of its deployment boundary that leads to a region of `grid` beyond the barrier.
  MissionMetrics(const ReachabilityMap& reach, const FreeSpaceGrid& grid, const Config& config);

  void setWorldName(std::string name) { world_ = std::move(name); }
  /// Extends the mission's time span [first, last] with a sim time [s].
  void observeTime(double t_s);
  /// A zone; the first record of an id is kept (later ones only confirm it).
  void addDeployment(const DeploymentRecord& zone);
  void addHandoff(const HandoffRecord& record);
  /// The size of the ground robot's full map, latest value [bytes].
  void setMapBytes(double bytes, const std::string& source);
  /// The handoff payload computed from what the aerial side published (graph + zone) [bytes],
  /// used when no handoff record gives one.
  void setPayloadEstimate(double bytes, const std::string& source);
  /// The simulator's status: `stuck` 1 / 0 says whether the ground robot is stuck; -1 reads it from
  /// the text ("stuck" not followed by false/0/no). `fall`: the robot drove over a drop.
  void addSimStatus(double t_s, const std::string& text, int stuck = -1, bool fall = false);
  /// A planner's status (kept when it changes).
  void addPlannerStatus(EvalRobot r, double t_s, const std::string& text);
  void setNodeCpu(std::vector<NodeCpuRecord> cpu) { cpu_ = std::move(cpu); }
  void setRealtimeFactor(double rtf) { rtf_ = rtf; }
  /// Something that could not be measured, for the report (said once).
  void note(const std::string& text);
  /// The latest graph of a robot, in the world frame (drawn on the map).
  void setGraph(EvalRobot r, std::vector<GraphPoint> nodes) {
    graphs_[static_cast<int>(r)] = std::move(nodes);
  }
  const std::vector<GraphPoint>& graph(EvalRobot r) const { return graphs_[static_cast<int>(r)]; }

  /// Horizontal distance to the nearest barrier point on the same level (|Δz| <=
  /// same_level_dz_m; 3D to any point when none is on that level) [m]; NaN without a boundary.
  double distanceToBarrier(const Vec3d& p_W, Vec3d* nearest_W = nullptr) const;
  static bool statusSaysStuck(const std::string& text);

  const std::vector<DeploymentRecord>& deployments() const { return zones_; }
  const std::vector<HandoffRecord>& handoffs() const { return handoffs_; }
  const std::vector<StatusRecord>& statusLog() const { return status_; }
  const ReachabilityMap& reachability() const { return *reach_; }
  const std::vector<Vec3d>& barrier() const { return barrier_W_; }

  MissionSummary summarize(const CoverageTracker& coverage) const;

 private:
  /// The deployment's handoff (the first accepted record, else the first) and the payload.
  void summarizeHandoff(MissionSummary* s) const;
  /// Explored volumes, and the region beyond the barrier nearest the zone.
  void summarizeCoverage(const CoverageTracker& coverage, MissionSummary* s) const;
  const ReachabilityMap* reach_;
  Config config_;
  std::vector<Vec3d> barrier_W_;
  std::string world_;
  double t_first_ = kNoValue, t_last_ = kNoValue;
  std::vector<DeploymentRecord> zones_;
  std::vector<HandoffRecord> handoffs_;
  std::vector<StatusRecord> status_;
  std::vector<StatusRecord> stuck_;
  std::vector<StatusRecord> falls_;
  std::string last_status_[kNumEvalRobots];
  double map_bytes_ = kNoValue, payload_estimate_ = kNoValue;
  std::string map_source_, payload_estimate_source_;
  std::vector<NodeCpuRecord> cpu_;
  double rtf_ = kNoValue;
  std::vector<std::string> notes_;
  std::vector<GraphPoint> graphs_[kNumEvalRobots];
};

/// metrics.json: the summary as nested objects (deployment.*, handoff.*, coverage.*, ground.*,
/// aerial.*, nodes[], realtime_factor, …) in that order, indented by two spaces (nlohmann::json);
/// a value not measured (NaN, infinity) is null.
std::string metricsJson(const MissionSummary& s);

}  // namespace me
