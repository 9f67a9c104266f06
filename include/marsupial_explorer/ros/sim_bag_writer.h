// Writes a deterministic ROS bag of a simulated ground-robot run (make_bag): LiDAR, RGB-D,
// odometry, TF and ground truth, with the topics and frames of docs/sim.md. Not thread-safe.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>

namespace me {

// Topics (absolute; the standard layout other nodes remap from).
constexpr char kSimLidarTopic[] = "/ground/lidar/points";
constexpr char kSimColorTopic[] = "/ground/camera/color/image_raw";
constexpr char kSimColorInfoTopic[] = "/ground/camera/color/camera_info";
constexpr char kSimDepthTopic[] = "/ground/camera/aligned_depth_to_color/image_raw";
constexpr char kSimDepthInfoTopic[] = "/ground/camera/aligned_depth_to_color/camera_info";
constexpr char kSimOdomTopic[] = "/ground/odom";
constexpr char kSimTruePoseTopic[] = "/ground_truth/pose";
constexpr char kSimClassImageTopic[] = "/ground_truth/class_image";
// Frames.
constexpr char kSimMapFrame[] = "map";
constexpr char kSimOdomFrame[] = "ground/odom";
constexpr char kSimBaseFrame[] = "ground/base_link";
constexpr char kSimLidarFrame[] = "ground/lidar";
constexpr char kSimCameraFrame[] = "ground/camera_color_optical_frame";

struct SimBagConfig {
  std::string world_file;           //!< world YAML (resolved path)
  std::string route = "auto";       //!< "auto" (the world's route) or a route YAML file
  double duration_s = 30.0;         //!< > 0
  std::uint64_t seed = 7;           //!< same seed → byte-identical bag
  std::string out;                  //!< bag path
  double speed_mps = 0.5;           //!< unless the route file sets one, > 0
  double lidar_rate_hz = 10.0;      //!< > 0
  double camera_rate_hz = 15.0;     //!< > 0
  double odom_rate_hz = 50.0;       //!< odometry, /tf and the true pose, > 0
  std::string compression = "lz4";  //!< none, lz4, bz2
  double odom_scale_noise = 0.0;    //!< odometry drift (0 = odometry is the truth)
  double odom_yaw_noise_rad_per_m = 0.0;
  double start_time_s = 1000.0;  //!< stamp of the first message [s], > 0
  void validate() const;
};

struct SimBagStats {
  std::map<std::string, std::size_t> messages;  //!< per topic
  double route_length_m = 0.0;
  double distance_driven_m = 0.0;
};

/// Called after each LiDAR scan written: the bag time reached [s] and the counts so far.
using SimBagProgress = std::function<void(double t_s, const SimBagStats& so_far)>;

/// Writes the bag; throws std::runtime_error (or me::ConfigError) with a clear message.
SimBagStats writeSimBag(const SimBagConfig& config, const SimBagProgress& progress = nullptr);

}  // namespace me
