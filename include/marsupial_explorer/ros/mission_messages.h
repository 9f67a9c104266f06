// The evaluator's reading of the mission's messages, once for both of its front ends: a
// subscription's topic_tools::ShapeShifter (mission_evaluator_node) and a bag's
// rosbag::MessageInstance (replay_eval). Routes one message by topic and type to
// MissionEvaluation; a message of the wrong type on a topic it reads is noted in the report
// (once per topic and type: MissionMetrics::note keeps each text once), never read as another.
#pragma once

#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/ros/mission_evaluator_node.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <marsupial_explorer/DeploymentZone.h>
#include <marsupial_explorer/HandoffLog.h>
#include <marsupial_explorer/NavigationGraph.h>
#include <marsupial_explorer/VoxelBlockArray.h>
#include <ros/time.h>
#include <std_msgs/String.h>

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace me {

/// A frame's pose in the map frame at a stamp; nullopt when TF does not know it.
using MapLookup = std::function<std::optional<Transform>(const std::string&, const ros::Time&)>;

class MissionMessageReader {
 public:
  MissionMessageReader(MissionEvaluation* eval, MissionTopics topics, MapLookup in_map)
      : eval_(eval), topics_(std::move(topics)), in_map_(std::move(in_map)) {}

  const MissionTopics& topics() const { return topics_; }
  /// The topics read (every one of MissionTopics except the truth poses and the evaluator's own
  /// diagnostics, which the front ends handle).
  std::vector<std::string> topicsRead() const {
    const MissionTopics& t = topics_;
    return {t.ground_zone,   t.aerial_zone,   t.ground_handoff_log, t.aerial_handoff_log,
            t.tsdf_blocks,   t.unified_graph, t.ground_graph,       t.aerial_graph,
            t.ground_status, t.aerial_status, t.sim_status};
  }

  /// Reads `m` (getDataType(), instantiate<T>()) received on `topic` at sim time t_s. Returns
  /// false when the topic is not one it reads.
  template <class Message>
  bool read(const std::string& topic, const Message& m, double t_s) {
    namespace mm = ::marsupial_explorer;
    const MissionTopics& tp = topics_;
    const std::string& type = m.getDataType();
    if (topic == tp.ground_zone) {
      if (!expect(topic, type, "marsupial_explorer/DeploymentZone")) return true;
      const auto z = m.template instantiate<mm::DeploymentZone>();
      const auto T = in_map_(z->header.frame_id, z->header.stamp);
      if (T) {
        eval_->onDeploymentZone(*z, *T);
      } else {
        eval_->metrics().note("a deployment zone in an unknown frame was dropped");
      }
    } else if (topic == tp.aerial_zone) {
      if (expect(topic, type, "marsupial_explorer/DeploymentZone")) {
        eval_->onAerialDeploymentZone(*m.template instantiate<mm::DeploymentZone>());
      }
    } else if (topic == tp.ground_handoff_log || topic == tp.aerial_handoff_log) {
      if (expect(topic, type, "marsupial_explorer/HandoffLog")) {
        eval_->onHandoffLog(*m.template instantiate<mm::HandoffLog>());
      }
    } else if (topic == tp.tsdf_blocks) {
      if (expect(topic, type, "marsupial_explorer/VoxelBlockArray")) {
        eval_->onTsdfBlocks(*m.template instantiate<mm::VoxelBlockArray>());
      }
    } else if (topic == tp.unified_graph || topic == tp.ground_graph || topic == tp.aerial_graph) {
      if (!expect(topic, type, "marsupial_explorer/NavigationGraph")) return true;
      const auto g = m.template instantiate<mm::NavigationGraph>();
      const auto T = in_map_(g->header.frame_id, g->header.stamp);
      if (topic == tp.unified_graph) {
        eval_->onUnifiedGraph(*g, T ? *T : Transform::Identity());
        if (!T) eval_->metrics().note("the unified graph's frame was not in TF: drawn as given");
      } else if (T) {
        eval_->onGraph(topic == tp.ground_graph ? EvalRobot::kGround : EvalRobot::kAerial, *g, *T);
      }
    } else if (topic == tp.ground_status || topic == tp.aerial_status) {
      if (expect(topic, type, "std_msgs/String")) {
        eval_->onPlannerStatus(topic == tp.ground_status ? EvalRobot::kGround : EvalRobot::kAerial,
                               t_s, m.template instantiate<std_msgs::String>()->data);
      }
    } else if (topic == tp.sim_status) {
      if (expect(topic, type, "diagnostic_msgs/DiagnosticArray")) {
        eval_->onDiagnostics(*m.template instantiate<diagnostic_msgs::DiagnosticArray>());
      }
    } else {
      return false;
    }
    return true;
  }

 private:
  /// True when `type` is `wanted`; otherwise notes the topic's type in the report.
  bool expect(const std::string& topic, const std::string& type, const char* wanted) {
    if (type == wanted) return true;
    eval_->metrics().note(topic + " messages of type " + type + " were not read (expected " +
                          wanted + ")");
    return false;
  }

  MissionEvaluation* eval_;
  MissionTopics topics_;
  MapLookup in_map_;
};

}  // namespace me
