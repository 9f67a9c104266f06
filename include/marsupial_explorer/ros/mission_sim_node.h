// mission_sim_node (docs/mission_sim_node.md): the closed-loop simulation of a mission in
// a sim World. Simulates the Husky (GroundDriver: follows /ground/planned_path or
// /ground/way_point, stops where the ground truth says it cannot drive) and the drone
// (AerialDriver: rides on the Husky until the handoff was accepted — graph_handoff_node publishes
// /aerial/unified_graph (latched) only then — and then follows /aerial/way_point), and publishes
// /clock (sim time, paced to a real-time factor `rate`, slower when the CPU cannot keep up), both
// robots' LiDAR, the Husky's RGB-D, odometry, TF and ground truth with make_bag's topics and
// frames, and mission_sim/status (DiagnosticArray: ground stuck flag and reason, aerial state,
// endurance left, real-time factor). Everything runs on the single ROS spinner thread (one wall
// timer steps the simulation).
#pragma once

#include "marsupial_explorer/mission/aerial_driver.h"
#include "marsupial_explorer/mission/ground_driver.h"
#include "marsupial_explorer/mission/traversal_check.h"
#include "marsupial_explorer/sim/lidar_model.h"
#include "marsupial_explorer/sim/rgbd_model.h"
#include "marsupial_explorer/sim/robot_model.h"
#include "marsupial_explorer/sim/world.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <marsupial_explorer/NavigationGraph.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace me {

class MissionSimNode {
 public:
  struct Config {
    std::string world;              //!< name in config/worlds/ or a YAML path (required)
    std::uint64_t seed = 7;         //!< sensor noise seed
    double rate = 1.0;              //!< target real-time factor, (0, 100]
    double physics_rate_hz = 50.0;  //!< drivers, odometry and /tf, (0, 1000]
    double ground_lidar_rate_hz = 10.0;
    double camera_rate_hz = 2.5;  //!< RGB-D; 15 Hz (make_bag) does not keep up on 2 cores
    double aerial_lidar_rate_hz = 10.0;
    double aerial_lidar_rate_mounted_hz = 2.0;    //!< while riding on the Husky, 0 = off
    double status_rate_hz = 1.0;                  //!< mission_sim/status per sim second
    std::string ground_command = "planned_path";  //!< planned_path | way_point
    std::string aerial_command = "planned_path";  //!< planned_path | way_point
    double command_timeout_s = 5.0;  //!< stop when no command for this long (sim) [s], 0 = never
    std::string map_frame = "map";
    std::vector<double> aerial_odom_in_map = {0.0, 0.0, 0.0, 0.0};  //!< [x, y, z, yaw]
    double duration_s = 0.0;  //!< sim seconds after which the node shuts down, 0 = never
    void validate() const;
  };

  MissionSimNode(ros::NodeHandle& nh, ros::NodeHandle& nh_private);

 private:
  void tick(const ros::WallTimerEvent&);
  void stepOnce();
  void publishTf(const ros::Time& stamp);
  void publishGroundLidar(const ros::Time& stamp, std::uint64_t index);
  void publishCamera(const ros::Time& stamp, std::uint64_t index);
  void publishAerialLidar(const ros::Time& stamp, std::uint64_t index);
  void publishStatus(const ros::Time& stamp);
  /// A planner's path in the world frame; false (and a counted drop) on an unknown frame.
  bool pathToWorld(const nav_msgs::Path& msg, bool aerial, std::vector<Vec3d>* path_W);
  void pathCallback(const nav_msgs::Path::ConstPtr& msg);
  void groundWaypointCallback(const geometry_msgs::PoseStamped::ConstPtr& msg);
  void aerialWaypointCallback(const geometry_msgs::PoseStamped::ConstPtr& msg);
  void aerialPathCallback(const nav_msgs::Path::ConstPtr& msg);
  void unifiedGraphCallback(const marsupial_explorer::NavigationGraph::ConstPtr& msg);
  void launchAerial(const std::string& why);
  /// Point of a command in the world frame; false (counted) for an unknown frame.
  bool toWorld(const std::string& frame, const Vec3d& p, bool aerial, Vec3d* p_W);

  Config config_;
  std::unique_ptr<World> world_;
  RobotModel husky_ = RobotModel::husky(), drone_ = RobotModel::aerial();
  std::unique_ptr<TraversalCheck> check_;
  std::unique_ptr<GroundDriver> ground_;
  std::unique_ptr<AerialDriver> aerial_;
  LidarModel ground_lidar_,
      aerial_lidar_;  //!< each robot's own sensor (ground/lidar/, aerial/lidar/)
  RgbdModel camera_;
  Transform T_map_aodom_ = Transform::Identity();

  ros::Publisher clock_pub_, tf_pub_, tf_static_pub_, status_pub_;
  ros::Publisher g_lidar_pub_, g_color_pub_, g_color_info_pub_, g_depth_pub_, g_depth_info_pub_,
      g_odom_pub_, g_truth_pub_, g_class_pub_, a_lidar_pub_, a_odom_pub_, a_truth_pub_;
  ros::Subscriber path_sub_, g_wp_sub_, a_wp_sub_, a_path_sub_, unified_sub_;
  ros::WallTimer timer_;

  std::uint64_t step_ = 0;      //!< physics steps done
  std::uint64_t t_ns_ = 0;      //!< sim time since the start [ns]
  std::uint64_t start_ns_ = 0;  //!< /clock at step 0 [ns]
  std::uint64_t next_g_lidar_ = 0, next_camera_ = 0, next_a_lidar_ = 0, next_status_ = 0,
                next_log_ = 0;
  std::uint64_t g_lidar_index_ = 0, camera_index_ = 0, a_lidar_index_ = 0;  //!< noise streams
  std::uint64_t g_lidar_count_ = 0, camera_count_ = 0, a_lidar_count_ = 0;  //!< published
  std::uint64_t last_command_ns_ = 0;
  bool have_command_ = false;
  ros::WallTime next_wall_, wall_start_;
  double rtf_window_sim_s_ = 0.0;
  ros::WallTime rtf_window_start_;
  double rtf_ = 0.0;
  std::size_t commands_dropped_ = 0, aerial_waypoints_ = 0, ground_commands_ = 0;
  std::string launch_reason_;
  bool last_stuck_ = false;
  bool last_fallen_ = false;
  AerialState last_aerial_state_ = AerialState::kMounted;
};

}  // namespace me
